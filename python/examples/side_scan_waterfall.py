#!/usr/bin/env python3
"""A side-scan waterfall of the sample bay, plotted with matplotlib.

    PYTHONPATH=build/python python3 python/examples/side_scan_waterfall.py [--out waterfall.png]

A local render_server renders 200 pings along a straight line 15 m deep (render_many,
in order); port is drawn far to near on the left, starboard near to far on the right.
"""

import argparse
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import bathyray  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="waterfall.png")
    parser.add_argument("--pings", type=int, default=200)
    args = parser.parse_args()
    scene_path = os.path.join(ROOT, "terrains", "sample_bay_scene.yaml")
    with bathyray.local_server() as server, bathyray.RenderClient(server.address) as client:
        scene = client.load_scene(scene_path)
        requests = [client.request("side_scan", scene, (10.0 + 0.5 * k, 100.0, 15.0, 0, 0, 0),
                                   spec={"samples_per_channel": 1024, "max_range_m": 50},
                                   seed=k)
                    for k in range(args.pings)]
        pings = list(client.render_many(requests))
    rows = np.stack([np.concatenate([p.port[::-1], p.starboard]) for p in pings])
    spacing = pings[0].sample_spacing_m
    half = rows.shape[1] // 2 * spacing
    plt.figure(figsize=(8, 6))
    plt.imshow(rows, cmap="copper", aspect="auto", origin="lower", vmin=100, vmax=190,
               extent=(-half, half, 10.0, 10.0 + 0.5 * args.pings))
    plt.xlabel("slant range, m (port < 0 < starboard)")
    plt.ylabel("north, m")
    plt.colorbar(label="dB re 1 uPa after TVG")
    plt.title("Bathyray side-scan, sample bay")
    plt.savefig(args.out, dpi=100, bbox_inches="tight")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
