#!/usr/bin/env python3
"""Side-scan frames/s through bathyray.RenderClient.render_many against the C++ client
(load_bench) on the same render_server, with the same scene and requests.

    PYTHONPATH=build/python python3 bench/python_render_many.py [--build build] [--runs 5]

load_bench --dump-requests writes the benchmark suite's terrain and 500 side-scan
requests (2 x 2048 samples at 75 m, 0.5 M triangles at --cells 501); one render_server
(--threads 2) serves both clients in turn, alternating, each for --seconds after a warm-up,
both with one stream and --window frames in flight. Prints each run and the medians; the
ratio is Python / C++.
"""

import argparse
import json
import os
import statistics
import struct
import subprocess
import sys
import tempfile
import time

import bathyray
from bathyray.client import FrameRequest
from bathyray.scene import Scene
from bathyray.v1 import render_service_pb2


def read_requests(path):
    with open(path, "rb") as f:
        data = f.read()
    requests, offset = [], 0
    while offset < len(data):
        (size,) = struct.unpack_from("<I", data, offset)
        message = render_service_pb2.RenderRequest()
        message.ParseFromString(data[offset + 4:offset + 4 + size])
        requests.append(message)
        offset += 4 + size
    return requests


def python_rate(client, scene, templates, seconds, warmup_s, window):
    def frames():
        k = 0
        while True:
            message = render_service_pb2.RenderRequest()
            message.CopyFrom(templates[k % len(templates)])
            message.ClearField("sequence")
            yield FrameRequest("side_scan", scene, message)
            k += 1

    start = time.monotonic()
    counted, measure_from = 0, start + warmup_s
    for frame in client.render_many(frames(), window=window):
        now = time.monotonic()
        if now >= measure_from:
            counted += 1
        if now >= measure_from + seconds:
            break
        assert frame.port.size > 0
    return counted / seconds


def cpp_rate(load_bench, address, cells, seconds, warmup_s, window, folder):
    out = os.path.join(folder, "load.json")
    subprocess.run([load_bench, "--server", address, "--sensor", "sss", "--cells", str(cells),
                    "--streams", "1", "--window", str(window), "--seconds", str(seconds),
                    "--warmup", str(warmup_s), "--json", out],
                   check=True, stdout=subprocess.DEVNULL)
    with open(out, encoding="utf-8") as f:
        return json.load(f)["total"]["fps"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--seconds", type=float, default=5.0)
    parser.add_argument("--warmup", type=float, default=1.0)
    parser.add_argument("--window", type=int, default=32)
    parser.add_argument("--cells", type=int, default=501)
    args = parser.parse_args()
    load_bench = os.path.join(args.build, "bench", "load_bench")
    with tempfile.TemporaryDirectory(prefix="bathyray-pybench-") as folder:
        subprocess.run([load_bench, "--sensor", "sss", "--cells", str(args.cells),
                        "--dump-requests", folder], check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(folder, "scene_bundle.pb"), "rb") as f:
            bundle = f.read()
        with open(os.path.join(folder, "scene_id.txt"), encoding="ascii") as f:
            scene = Scene(f.read().strip(), "bench suite terrain", bundle)
        templates = read_requests(os.path.join(folder, "requests.pb"))
        with bathyray.local_server(threads=2) as server, \
                bathyray.RenderClient(server.address) as client:
            client.upload_scene(scene)
            py, cpp = [], []
            for run in range(args.runs):
                cpp.append(cpp_rate(load_bench, server.address, args.cells, args.seconds,
                                    args.warmup, args.window, folder))
                py.append(python_rate(client, scene, templates, args.seconds, args.warmup,
                                      args.window))
                print(f"run {run + 1}: C++ {cpp[-1]:.0f} frames/s, Python {py[-1]:.0f} frames/s, "
                      f"ratio {py[-1] / cpp[-1]:.3f}", flush=True)
    ratios = [p / c for p, c in zip(py, cpp)]
    print(json.dumps({"schema": "bathyray.python_render_many.v1", "cells": args.cells,
                      "window": args.window, "runs": args.runs,
                      "cpp_fps_median": statistics.median(cpp),
                      "python_fps_median": statistics.median(py),
                      "ratio_median": statistics.median(ratios)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
