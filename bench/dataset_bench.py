#!/usr/bin/env python3
"""Dataset throughput: samples per minute of `dynamics_client dataset` on the standard
config (dynamics_client/datasets/standard.yaml), with the embedded render service and
with two loopback render_servers, and how busy the renderers were (the goal: >= 90 %,
i.e. world generation, encoding and writing stay off the critical path).

Busy fraction = render-worker wall seconds spent rendering / (flying time x workers):
the embedded service reports it itself; the servers' /metrics give
bathyray_worker_busy_seconds (scraped before and after the run).

Each configuration runs --repetitions times (default 3) into fresh folders; medians
are reported. Writes a JSON report (--json) and prints a table.

  python3 bench/dataset_bench.py --bin-dir build [--samples 10] [--repetitions 3]
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_dataset(client, config, out, servers=None, concurrent=0):
    cmd = [client, "dataset", "--config", config, "--out", out]
    if concurrent:
        cmd += ["--concurrent", str(concurrent)]
    if servers:
        cmd += ["--server", servers]
    start = time.monotonic()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = time.monotonic() - start
    if proc.returncode != 0:
        sys.exit("dataset run failed:\n" + proc.stdout + proc.stderr)
    m = re.search(r"time\s+([\d.]+) s, ([\d.]+) samples/min, ([\d.]+) frames/s", proc.stdout)
    busy = re.search(r"renderers (\d+) % busy", proc.stdout)
    return {"wall_s": float(m.group(1)), "samples_per_min": float(m.group(2)),
            "frames_per_s": float(m.group(3)),
            "busy": float(busy.group(1)) / 100.0 if busy else None, "process_wall_s": wall}


def scrape(port):
    text = urllib.request.urlopen(f"http://127.0.0.1:{port}/metrics", timeout=5).read().decode()
    values = {}
    for name in ("bathyray_worker_busy_seconds", "bathyray_workers"):
        m = re.search(rf"^{name} ([0-9.e+-]+)$", text, re.M)
        values[name] = float(m.group(1)) if m else 0.0
    return values


def start_server(server_bin, work, name, threads):
    port_file = os.path.join(work, name + ".port")
    log = open(os.path.join(work, name + ".log"), "w")
    proc = subprocess.Popen([server_bin, "--listen", "127.0.0.1:0", "--port-file", port_file,
                             "--threads", str(threads), "--metrics-port", "0"],
                            stdout=log, stderr=subprocess.STDOUT)
    for _ in range(400):
        if os.path.exists(port_file) and os.path.getsize(port_file) > 0:
            break
        time.sleep(0.05)
    port = int(open(port_file).read().strip())
    for _ in range(100):
        m = re.search(r"metrics on http://[^:]+:(\d+)/metrics", open(log.name).read())
        if m:
            return proc, port, int(m.group(1))
        time.sleep(0.05)
    sys.exit("no metrics port in " + log.name)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", default=os.path.join(ROOT, "build"))
    ap.add_argument("--samples", type=int, default=10)
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--server-threads", type=int, default=1,
                    help="worker threads per loopback server (2 servers x 1 = the 2 cores)")
    ap.add_argument("--concurrent", type=int, default=0,
                    help="samples flown at once (default: the tool's, two per server)")
    ap.add_argument("--json", default="")
    args = ap.parse_args()
    client = os.path.join(args.bin_dir, "dynamics_client", "dynamics_client")
    server_bin = os.path.join(args.bin_dir, "render_server", "render_server")
    work = tempfile.mkdtemp(prefix="bathyray_dataset_bench_")
    config = os.path.join(work, "standard.yaml")
    text = open(os.path.join(ROOT, "dynamics_client", "datasets", "standard.yaml")).read()
    text = re.sub(r"^samples: \d+", f"samples: {args.samples}", text, flags=re.M)
    text = text.replace("vehicle_file:", "# vehicle_file:")
    open(config, "w").write(text)
    load_before = os.getloadavg()[0]
    results = {"embedded": [], "two_servers": []}
    servers = []
    try:
        for rep in range(args.repetitions):
            out = os.path.join(work, f"embedded_{rep}")
            results["embedded"].append(run_dataset(client, config, out, None, args.concurrent))
            shutil.rmtree(out, ignore_errors=True)
        servers = [start_server(server_bin, work, n, args.server_threads) for n in ("a", "b")]
        target = ",".join(f"127.0.0.1:{port}" for _, port, _ in servers)
        for rep in range(args.repetitions):
            before = [scrape(m) for _, _, m in servers]
            out = os.path.join(work, f"farm_{rep}")
            r = run_dataset(client, config, out, target, args.concurrent)
            after = [scrape(m) for _, _, m in servers]
            busy_s = sum(a["bathyray_worker_busy_seconds"] - b["bathyray_worker_busy_seconds"]
                         for a, b in zip(after, before))
            workers = sum(a["bathyray_workers"] for a in after)
            r["busy"] = busy_s / (r["wall_s"] * workers) if workers else None
            results["two_servers"].append(r)
            shutil.rmtree(out, ignore_errors=True)
    finally:
        for proc, _, _ in servers:
            proc.terminate()
            proc.wait()
        shutil.rmtree(work, ignore_errors=True)

    def med(rows, key):
        vals = [r[key] for r in rows if r[key] is not None]
        return statistics.median(vals) if vals else None

    report = {"schema": "bathyray.dataset_bench.v1", "samples": args.samples,
              "repetitions": args.repetitions, "cpu_count": os.cpu_count(),
              "load_before": load_before, "load_after": os.getloadavg()[0], "runs": results}
    for name in results:
        report[name] = {k: med(results[name], k) for k in ("samples_per_min", "frames_per_s", "busy", "wall_s")}
    report["two_servers_over_embedded"] = (report["two_servers"]["samples_per_min"] /
                                           report["embedded"]["samples_per_min"])
    print(f"dataset bench: standard config, {args.samples} samples, medians of {args.repetitions} "
          f"(load {load_before:.1f} -> {report['load_after']:.1f}, {os.cpu_count()} cores)")
    print("| render service | samples/min | frames/s | renderers busy |")
    print("|---|---|---|---|")
    for name, label in (("embedded", "embedded (2 workers)"),
                        ("two_servers", f"2 loopback servers x {args.server_threads} worker")):
        r = report[name]
        busy = f"{100 * r['busy']:.0f} %" if r["busy"] is not None else "-"
        print(f"| {label} | {r['samples_per_min']:.1f} | {r['frames_per_s']:.0f} | {busy} |")
    print(f"two servers / embedded: {report['two_servers_over_embedded']:.2f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(report, f, indent=2)


if __name__ == "__main__":
    main()
