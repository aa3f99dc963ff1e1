#!/usr/bin/env python3
"""Turns one benchmark-suite run (scripts/bench.sh) into report.md, summary.json and plots.

Reads RUN_DIR/raw/*.json (Google Benchmark JSON), RUN_DIR/raw/camera_bench*.txt
(camera_bench's own table), RUN_DIR/raw/manifest.tsv (what ran, with which status) and
RUN_DIR/machine.json (CPU, cores, load average before and after, written by bench.sh).

Rates: one benchmark iteration is one ping (or frame), timed in real time, so a
repetition's rate is 1 / real_time (pings/s, summed over threads). Per workload the
report gives the median over repetitions with min and max; every baseline's ratio is
ours_per_s / baseline_per_s of those medians (ours relative to the baseline: < 1 slower,
> 1 faster). A group whose repetitions spread by more than NOISE_SPREAD of the median is
flagged noisy; the run is flagged "heavy noise" when the load average exceeded the core
count or more than a quarter of the groups are noisy.

Standard library only; plots are drawn by gnuplot (gnuplot-nox) when it is installed.
"""
import argparse
import datetime
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys

NOISE_SPREAD = 0.25

WORKLOAD_DOCS = {
    "echo_1024": "echo-sounder ping: 3° cone half-angle, 200 m, 1024 rays",
    "sidescan_2x2048_75m": "side-scan ping: 2 × 2048 samples at 75 m, 4 rays per sample",
    "mbes_256x11_60m": "multibeam ping: 256 beams × 11 rays at 60 m (DAVE)",
    "mbes_256x114_60m": "multibeam ping: 256 beams × 114 rays at 60 m (DAVE)",
    "mbes_512x11_60m": "multibeam ping: 512 beams × 11 rays at 60 m (DAVE)",
    "mbes_512x114_60m": "multibeam ping: 512 beams × 114 rays at 60 m (DAVE)",
    "camera_640x480": "camera frame 640 × 480, water shading, raw",
    "camera_1280x960": "camera frame 1280 × 960, water shading, raw",
}
WORKLOAD_ORDER = list(WORKLOAD_DOCS)

BASELINES = {
    "embree": ("bare_embree", "bare Embree rtcIntersect16, same rays"),
    "cgal": ("cgal_aabb", "CGAL AABB tree first_intersection, same rays"),
    "raster": ("osmesa_raster", "OSMesa depth/normal image converted to beams"),
    "bare_all": ("bare_llvmpipe", "bare llvmpipe draw of every triangle, trivial shader"),
    "bare_culled": ("bare_llvmpipe_culled", "bare llvmpipe draw, same culled tiles and LOD"),
}
BUILD_IMPLS = {"embree": "Embree BVH (ours)", "cgal": "CGAL AABB tree", "raster": "GL upload (raster)"}

TIME_UNIT_S = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def triangles_label(n):
    if n >= 1e6:
        return f"{n / 1e6:g}M"
    if n >= 1e3:
        return f"{n / 1e3:g}k"
    return str(int(n))


def parse_suite_name(run_name):
    """suite/<workload>/<impl>/cells:<n>[/lp_threads:<k>][/...GB suffixes] -> dict or None."""
    parts = run_name.split("/")
    if len(parts) < 4 or parts[0] != "suite" or not parts[3].startswith("cells:"):
        return None
    out = {"workload": parts[1], "impl": parts[2], "cells": int(parts[3][6:]), "lp_threads": None}
    for p in parts[4:]:
        if p.startswith("lp_threads:"):
            out["lp_threads"] = int(p[len("lp_threads:"):])
    return out


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def repetition_groups(doc):
    """run_name -> list of per-repetition benchmark entries (run_type 'iteration')."""
    groups = {}
    for b in doc.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        groups.setdefault(b.get("run_name", b["name"]), []).append(b)
    return groups


def rate_per_s(entry):
    """Pings (iterations) per second of one repetition, from its real time per iteration."""
    return 1.0 / (entry["real_time"] * TIME_UNIT_S[entry.get("time_unit", "ns")])


def cpu_bound_per_s(entry):
    """The rate if every thread had a core to itself: threads / CPU time per iteration."""
    cpu_s = entry["cpu_time"] * TIME_UNIT_S[entry.get("time_unit", "ns")]
    return entry.get("threads", 1) / cpu_s if cpu_s > 0 else float("nan")


def stats(values):
    med = statistics.median(values)
    lo, hi = min(values), max(values)
    spread = (hi - lo) / med if med > 0 else 0.0
    return {"median": med, "min": lo, "max": hi, "n": len(values), "spread": spread,
            "noisy": len(values) > 1 and spread > NOISE_SPREAD}


def read_manifest(run_dir):
    path = os.path.join(run_dir, "raw", "manifest.tsv")
    runs = []
    if os.path.exists(path):
        with open(path, encoding="utf-8") as f:
            for line in f:
                line = line.rstrip("\n")
                if not line or line.startswith("#"):
                    continue
                cols = line.split("\t")
                cols += [""] * (5 - len(cols))
                runs.append({"run": cols[0], "binary": cols[1], "status": cols[2],
                             "output": cols[3], "note": cols[4]})
    return runs


CAMERA_ROW = re.compile(
    r"^(?P<tri>[\d.]+)M\s+(?P<w>\d+)x(?P<h>\d+)\s+(?P<case>\S+)\s+(?P<render>[\d.]+)ms\s+"
    r"(?P<readback>[\d.]+)ms\s+(?P<effects>[\d.]+)ms\s+(?P<encode>[\d.]+)ms\s+\S+\s+\S+\s+"
    r"(?P<fps>[\d.]+)\s+(?P<ratio>[\d.]+)\s*$")
CAMERA_THREADS = re.compile(
    r"^(?P<tri>[\d.]+)M\s+(?P<w>\d+)x(?P<h>\d+)\s+threads\s+two contexts in two threads:\s+"
    r"(?P<fps>[\d.]+) fps")


def parse_camera(path, lp_threads):
    """camera_bench's table -> {(workload, triangles, lp_threads): {case: fps}}."""
    rows = {}
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            m = CAMERA_ROW.match(line.strip()) or CAMERA_THREADS.match(line.strip())
            if not m:
                continue
            key = (f"camera_{m['w']}x{m['h']}", int(round(float(m["tri"]) * 1e6)), lp_threads)
            case = m.groupdict().get("case") or "two_contexts"
            rows.setdefault(key, {})[case] = float(m["fps"])
    return rows


def build_summary(run_dir, mode):
    raw = os.path.join(run_dir, "raw")
    machine_path = os.path.join(run_dir, "machine.json")
    machine = load_json(machine_path) if os.path.exists(machine_path) else {}
    manifest = read_manifest(run_dir)

    # (workload, cells, threads) -> impl -> per-repetition entries
    suite = {}
    build = {}  # (impl, cells) -> entries
    components = []
    json_files = sorted(f for f in os.listdir(raw) if f.endswith(".json")) if os.path.isdir(raw) else []
    for fname in json_files:
        doc = load_json(os.path.join(raw, fname))
        for run_name, entries in repetition_groups(doc).items():
            parsed = parse_suite_name(run_name)
            if parsed is None:
                per_s = [rate_per_s(e) for e in entries]
                components.append({"file": fname, "name": run_name, "per_s": stats(per_s),
                                   "items_per_s": stats([e["items_per_second"] for e in entries])
                                   if all("items_per_second" in e for e in entries) else None})
                continue
            if parsed["workload"] == "build":
                build.setdefault((parsed["impl"], parsed["cells"]), []).extend(entries)
                continue
            threads = parsed["lp_threads"] if parsed["lp_threads"] is not None else entries[0].get("threads", 1)
            suite.setdefault((parsed["workload"], parsed["cells"], threads), {}).setdefault(
                parsed["impl"], []).extend(entries)

    workloads = []
    noisy_groups = total_groups = 0
    for (workload, cells, threads), impls in suite.items():
        if "ours" not in impls:
            continue
        ours = impls["ours"]
        ours_stats = stats([rate_per_s(e) for e in ours])
        total_groups += 1
        noisy_groups += ours_stats["noisy"]
        tri = int(ours[0].get("triangles", 2 * (cells - 1) ** 2))
        entry = {
            "name": f"{workload}/tri:{triangles_label(tri)}/threads:{threads}",
            "workload": workload, "doc": WORKLOAD_DOCS.get(workload, ""),
            "triangles": tri, "cells": cells, "threads": threads,
            "rays_per_ping": int(ours[0].get("rays_per_ping", 0)),
            "ours_per_s": ours_stats["median"], "ours_min_per_s": ours_stats["min"],
            "ours_max_per_s": ours_stats["max"], "repetitions": ours_stats["n"],
            "spread": ours_stats["spread"], "noisy": ours_stats["noisy"],
            "ours_cpu_bound_per_s": statistics.median(cpu_bound_per_s(e) for e in ours),
            "baselines": [],
        }
        for impl in ("embree", "cgal", "raster"):
            if impl not in impls:
                continue
            b = stats([rate_per_s(e) for e in impls[impl]])
            total_groups += 1
            noisy_groups += b["noisy"]
            name, doc = BASELINES[impl]
            entry["baselines"].append({
                "name": name, "doc": doc, "per_s": b["median"], "min_per_s": b["min"],
                "max_per_s": b["max"], "repetitions": b["n"], "noisy": b["noisy"],
                "ratio": entry["ours_per_s"] / b["median"],
                "cpu_bound_per_s": statistics.median(cpu_bound_per_s(e) for e in impls[impl]),
            })
        workloads.append(entry)

    # Camera: camera_bench's own medians of N frames (no repetitions: no min-max).
    camera_status = "not built"
    camera_runs = [r for r in manifest if r["binary"] == "camera_bench"]
    if camera_runs:
        camera_status = "; ".join(f"{r['run']}: {r['status']}" for r in camera_runs)
    for r in camera_runs:
        path = os.path.join(raw, r["output"]) if r["output"] else ""
        if not (r["status"] == "ok" or r["status"].startswith("partial")) or not os.path.exists(path):
            continue
        lp = int(r["note"].split("=")[1]) if r["note"].startswith("LP_NUM_THREADS=") else None
        rows = parse_camera(path, lp)
        if not rows:
            camera_status = f"{r['run']}: output not understood (see raw/{r['output']})"
        for (workload, tri, lp_threads), cases in rows.items():
            if "water-raw" not in cases:
                continue
            entry = {
                "name": f"{workload}/tri:{triangles_label(tri)}/threads:{lp_threads}",
                "workload": workload, "doc": WORKLOAD_DOCS.get(workload, ""), "triangles": tri,
                "threads": lp_threads, "ours_per_s": cases["water-raw"], "repetitions": None,
                "noisy": None, "source": "camera_bench (median of its frames)", "baselines": [],
            }
            if "two_contexts" in cases:
                entry["two_contexts_per_s"] = cases["two_contexts"]
            for case, impl in (("bare-all", "bare_all"), ("bare-culled", "bare_culled")):
                if case in cases:
                    name, doc = BASELINES[impl]
                    entry["baselines"].append({"name": name, "doc": doc, "per_s": cases[case],
                                               "ratio": cases["water-raw"] / cases[case]})
            workloads.append(entry)

    def order(w):
        wl = w["workload"]
        return (WORKLOAD_ORDER.index(wl) if wl in WORKLOAD_ORDER else 99, w["triangles"],
                w["threads"] or 0)
    workloads.sort(key=order)

    scene_build = []
    for (impl, cells), entries in sorted(build.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        s = stats([e["real_time"] * TIME_UNIT_S[e.get("time_unit", "ns")] for e in entries])
        scene_build.append({
            "impl": impl, "doc": BUILD_IMPLS.get(impl, impl), "cells": cells,
            "triangles": int(entries[0].get("triangles", 2 * (cells - 1) ** 2)),
            "build_s": s["median"], "build_min_s": s["min"], "build_max_s": s["max"],
            "rss_delta_mb": statistics.median(e.get("rss_delta_mb", float("nan")) for e in entries),
        })

    load_before = machine.get("load_average_before")
    cores = machine.get("cores")
    reasons = []
    if load_before and cores and load_before[0] > cores:
        reasons.append(f"load average {load_before[0]:.2f} before the run exceeds {cores} cores")
    load_after = machine.get("load_average_after")
    if load_after and cores and load_after[0] > 1.5 * cores:
        reasons.append(f"load average {load_after[0]:.2f} after the run exceeds 1.5 × {cores} cores")
    if total_groups and noisy_groups > 0.25 * total_groups:
        reasons.append(f"{noisy_groups} of {total_groups} measurements spread by more than "
                       f"{NOISE_SPREAD:.0%} of their median")
    return {
        "schema": 1, "mode": mode,
        "generated": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "machine": machine,
        "noise": {"heavy": bool(reasons), "reasons": reasons, "spread_threshold": NOISE_SPREAD,
                  "noisy_measurements": noisy_groups, "measurements": total_groups},
        "rate_definition": "pings (frames) per second: 1 / real time per iteration, median of "
                           "repetitions; ratio = ours_per_s / baseline per_s",
        "workloads": workloads, "scene_build": scene_build,
        "camera": {"status": camera_status},
        "runs": manifest,
        "components": components,
    }


def fmt_rate(x):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    if x >= 100:
        return f"{x:,.0f}"
    if x >= 10:
        return f"{x:.1f}"
    return f"{x:.2f}"


def fmt_ratio(x):
    if x is None:
        return "–"
    return f"{x:.2f}" if x < 10 else f"{x:.0f}"


def baseline(entry, name):
    for b in entry["baselines"]:
        if b["name"] == name:
            return b
    return None


def headline_rows(summary):
    """The largest terrain's acoustic rows and every camera row, as Markdown lines."""
    acoustic = [w for w in summary["workloads"] if not w["workload"].startswith("camera_")]
    if not acoustic:
        return []
    largest = max(w["triangles"] for w in acoustic)
    lines = ["| workload | rays/ping | threads | ours pings/s (min–max) | vs bare Embree | vs CGAL AABB | vs OSMesa raster |",
             "|---|---|---|---|---|---|---|"]
    for w in acoustic:
        if w["triangles"] != largest:
            continue
        cells = [f"{w['workload']} ({triangles_label(w['triangles'])} tri)", f"{w['rays_per_ping']:,}",
                 str(w["threads"]),
                 f"{fmt_rate(w['ours_per_s'])} ({fmt_rate(w['ours_min_per_s'])}–{fmt_rate(w['ours_max_per_s'])})"
                 + (" ⚠" if w["noisy"] else "")]
        for name in ("bare_embree", "cgal_aabb", "osmesa_raster"):
            b = baseline(w, name)
            cells.append(fmt_ratio(b["ratio"]) if b else "–")
        lines.append("| " + " | ".join(cells) + " |")
    camera = [w for w in summary["workloads"] if w["workload"].startswith("camera_")]
    if camera:
        lines += ["", "| camera workload | llvmpipe threads | ours frames/s | vs bare llvmpipe (all triangles) | vs bare llvmpipe (culled) |",
                  "|---|---|---|---|---|"]
        for w in camera:
            a, c = baseline(w, "bare_llvmpipe"), baseline(w, "bare_llvmpipe_culled")
            lines.append(f"| {w['workload']} ({triangles_label(w['triangles'])} tri) | {w['threads']} | "
                         f"{fmt_rate(w['ours_per_s'])} | {fmt_ratio(a['ratio']) if a else '–'} | "
                         f"{fmt_ratio(c['ratio']) if c else '–'} |")
    else:
        lines += ["", f"camera: {summary['camera']['status']}"]
    return lines


def write_report(summary, run_dir, plots):
    m = summary["machine"]
    out = ["# Bathyray benchmark report", ""]
    out.append(f"Mode `{summary['mode']}`, host `{m.get('host', '?')}`, {m.get('date', summary['generated'])}; "
               f"commit `{m.get('commit', '?')}`.")
    out.append(f"CPU: {m.get('cpu_model', '?')}, {m.get('cores', '?')} cores; "
               f"load average before {m.get('load_average_before', '?')}, after {m.get('load_average_after', '?')}.")
    noise = summary["noise"]
    if noise["heavy"]:
        out += ["", "**HEAVY NOISE: treat these figures as rough.** " + "; ".join(noise["reasons"]) + "."]
    else:
        out += ["", f"Noise: {noise['noisy_measurements']} of {noise['measurements']} measurements spread by "
                f"more than {noise['spread_threshold']:.0%}; load within the core count."]
    out += ["", "Rates are pings (frames) per second, real time, summed over threads: the median of the "
            "repetitions with min–max. Each baseline column is the ratio ours / baseline on the same "
            "rays and triangles (< 1: the baseline is faster; > 1: ours is faster). ⚠ marks a "
            f"measurement whose repetitions spread by more than {NOISE_SPREAD:.0%}.", "",
            "## Headline (largest terrain)", ""]
    out += headline_rows(summary)

    out += ["", "## Workloads", ""]
    for wl in WORKLOAD_ORDER:
        if any(w["workload"] == wl for w in summary["workloads"]):
            out.append(f"- `{wl}`: {WORKLOAD_DOCS[wl]}")
    out += ["", "Baselines: " + "; ".join(f"`{n}` {d}" for n, d in BASELINES.values()) + "."]

    out += ["", "## All acoustic measurements", "",
            "| workload | triangles | threads | rays/ping | ours pings/s (min–max) | ours if CPU-bound | bare Embree pings/s | CGAL pings/s | raster pings/s |",
            "|---|---|---|---|---|---|---|---|---|"]
    for w in summary["workloads"]:
        if w["workload"].startswith("camera_"):
            continue
        def col(name):
            b = baseline(w, name)
            return f"{fmt_rate(b['per_s'])} ({fmt_ratio(b['ratio'])})" if b else "–"
        out.append(f"| {w['workload']} | {triangles_label(w['triangles'])} | {w['threads']} | {w['rays_per_ping']:,} | "
                   f"{fmt_rate(w['ours_per_s'])} ({fmt_rate(w['ours_min_per_s'])}–{fmt_rate(w['ours_max_per_s'])})"
                   f"{' ⚠' if w['noisy'] else ''} | {fmt_rate(w['ours_cpu_bound_per_s'])} | "
                   f"{col('bare_embree')} | {col('cgal_aabb')} | {col('osmesa_raster')} |")
    out += ["", "\"If CPU-bound\" is threads / CPU time per ping: what the rate would be with a core per "
            "thread; far above the measured rate means the machine was busy. Baseline cells give "
            "pings/s (ratio ours / baseline)."]

    out += ["", "## Scene build and memory", "",
            "| triangles | structure | build s (min–max) | RSS delta MiB |", "|---|---|---|---|"]
    for s in summary["scene_build"]:
        out.append(f"| {triangles_label(s['triangles'])} | {s['doc']} | {s['build_s']:.3f} "
                   f"({s['build_min_s']:.3f}–{s['build_max_s']:.3f}) | {s['rss_delta_mb']:.0f} |")

    out += ["", "## Plots", ""]
    if plots["status"] == "ok":
        for png, title in plots["files"]:
            out.append(f"![{title}](plots/{png})")
    else:
        out.append(f"plots skipped: {plots['status']}")

    out += ["", "## Runs", "", "| run | binary | status | raw output | note |", "|---|---|---|---|---|"]
    for r in summary["runs"]:
        out.append(f"| {r['run']} | {r['binary']} | {r['status']} | {r['output'] or '–'} | {r['note'] or ''} |")
    if summary["components"]:
        out += ["", "## Component benchmarks (their own binaries)", "",
                "| file | benchmark | per s, median (min–max) | items/s |", "|---|---|---|---|"]
        for c in summary["components"]:
            p = c["per_s"]
            items = fmt_rate(c["items_per_s"]["median"]) if c["items_per_s"] else "–"
            out.append(f"| {c['file']} | `{c['name']}` | {fmt_rate(p['median'])} ({fmt_rate(p['min'])}–{fmt_rate(p['max'])}) | {items} |")
    with open(os.path.join(run_dir, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")


def write_plots(summary, run_dir):
    gnuplot = shutil.which("gnuplot")
    if not gnuplot:
        return {"status": "gnuplot not installed (apt-get install gnuplot-nox)", "files": []}
    pdir = os.path.join(run_dir, "plots")
    os.makedirs(pdir, exist_ok=True)
    acoustic = [w for w in summary["workloads"] if not w["workload"].startswith("camera_")]
    if not acoustic:
        return {"status": "no acoustic measurements to plot", "files": []}
    largest = max(w["triangles"] for w in acoustic)
    impls = [("ours", None), ("bare Embree", "bare_embree"), ("CGAL AABB", "cgal_aabb"),
             ("OSMesa raster", "osmesa_raster")]

    def rate(w, name):
        if name is None:
            return w["ours_per_s"]
        b = baseline(w, name)
        return b["per_s"] if b else None

    def write_dat(fname, rows):
        with open(os.path.join(pdir, fname), "w", encoding="utf-8") as f:
            for block in rows:
                for r in block:
                    f.write(" ".join(str(v) for v in r) + "\n")
                f.write("\n\n")

    # 1. cost per ping vs rays per ping (largest terrain, 1 thread)
    blocks = []
    for _, name in impls:
        pts = sorted((w["rays_per_ping"], 1e3 / rate(w, name)) for w in acoustic
                     if w["triangles"] == largest and w["threads"] == 1 and rate(w, name))
        blocks.append(pts or [("NaN", "NaN")])
    write_dat("cost_vs_rays.dat", blocks)
    # 2. cost per ping vs terrain size (multibeam 512 x 114 and side-scan, 1 thread)
    blocks, titles2 = [], []
    for wl in ("mbes_512x114_60m", "sidescan_2x2048_75m"):
        for title, name in impls:
            pts = sorted((w["triangles"], 1e3 / rate(w, name)) for w in acoustic
                         if w["workload"] == wl and w["threads"] == 1 and rate(w, name))
            blocks.append(pts or [("NaN", "NaN")])
            titles2.append(f"{wl} {title}")
    write_dat("cost_vs_terrain.dat", blocks)
    # 3. rate vs threads (largest terrain), ours and bare Embree per workload
    blocks, titles3 = [], []
    for wl in WORKLOAD_ORDER:
        for title, name in impls[:2]:
            pts = sorted((w["threads"], rate(w, name)) for w in acoustic
                         if w["workload"] == wl and w["triangles"] == largest and rate(w, name))
            if pts:
                blocks.append(pts)
                titles3.append(f"{wl} {title}")
    write_dat("threads.dat", blocks or [[("NaN", "NaN")]])
    # 4. scene build time and memory vs terrain size
    blocks, titles4 = [], []
    for impl, doc in BUILD_IMPLS.items():
        pts = sorted((s["triangles"], s["build_s"], max(s["rss_delta_mb"], 0.01))
                     for s in summary["scene_build"] if s["impl"] == impl)
        if pts:
            blocks.append(pts)
            titles4.append(doc)
    write_dat("scene_build.dat", blocks or [[("NaN", "NaN", "NaN")]])

    def plot_cmds(dat, titles, using):
        return ", ".join(f"'{dat}' index {i} using {using} with linespoints title '{t}'"
                         for i, t in enumerate(titles))

    script = f"""
set terminal pngcairo size 900,600 noenhanced
set grid
set key outside right
set output 'cost_vs_rays.png'
set title 'Cost per ping vs rays per ping ({triangles_label(largest)} triangles, 1 thread)'
set logscale xy
set xlabel 'rays per ping'
set ylabel 'ms per ping'
plot {plot_cmds('cost_vs_rays.dat', [t for t, _ in impls], '1:2')}
set output 'cost_vs_terrain.png'
set title 'Cost per ping vs terrain size (1 thread)'
set xlabel 'triangles'
plot {plot_cmds('cost_vs_terrain.dat', titles2, '1:2')}
set output 'threads.png'
set title 'Pings per second vs threads ({triangles_label(largest)} triangles)'
unset logscale x
set xtics 1
set xlabel 'threads'
set ylabel 'pings per second'
plot {plot_cmds('threads.dat', titles3 or ['none'], '1:2')}
set terminal pngcairo size 1200,600 noenhanced
set output 'scene_build.png'
set key inside top left
set multiplot layout 1,2 title 'Scene build vs terrain size'
set logscale xy
set xtics auto
set xlabel 'triangles'
set ylabel 'build time, s'
set title 'time'
plot {plot_cmds('scene_build.dat', titles4 or ['none'], '1:2')}
set ylabel 'RSS delta, MiB'
set title 'memory'
plot {plot_cmds('scene_build.dat', titles4 or ['none'], '1:3')}
unset multiplot
"""
    with open(os.path.join(pdir, "plots.gp"), "w", encoding="utf-8") as f:
        f.write(script)
    proc = subprocess.run([gnuplot, "plots.gp"], cwd=pdir, capture_output=True, text=True)
    files = [("cost_vs_rays.png", "cost per ping vs rays per ping"),
             ("cost_vs_terrain.png", "cost per ping vs terrain size"),
             ("threads.png", "pings per second vs threads"),
             ("scene_build.png", "scene build time and memory vs terrain size")]
    missing = [f for f, _ in files if not os.path.exists(os.path.join(pdir, f))]
    if proc.returncode != 0 or missing:
        return {"status": f"gnuplot failed (exit {proc.returncode}): {proc.stderr.strip()[:500]}",
                "files": []}
    return {"status": "ok", "files": files}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir", help="a run directory written by scripts/bench.sh")
    ap.add_argument("--mode", default="full", help="full, quick or tiny (recorded in the report)")
    args = ap.parse_args(argv)
    if not os.path.isdir(os.path.join(args.run_dir, "raw")):
        print(f"bench_report: {args.run_dir}/raw: no such directory", file=sys.stderr)
        return 2
    summary = build_summary(args.run_dir, args.mode)
    plots = write_plots(summary, args.run_dir)
    summary["plots"] = plots
    with open(os.path.join(args.run_dir, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=1, ensure_ascii=False)
        f.write("\n")
    write_report(summary, args.run_dir, plots)
    print(f"bench_report: {len(summary['workloads'])} workloads -> {args.run_dir}/report.md, summary.json"
          + ("" if plots["status"] == "ok" else f" ({plots['status']})"))
    if summary["noise"]["heavy"]:
        print("bench_report: HEAVY NOISE: " + "; ".join(summary["noise"]["reasons"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
