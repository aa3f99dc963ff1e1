#!/usr/bin/env python3
"""ctest bench.report_tiny: the benchmark report generator on a fixture with known numbers
and on one real tiny run of the suite binaries.

  bench_report_test.py --bin-dir BUILD/bench

Fixture: hand-made Google Benchmark JSON (and a camera_bench table) whose medians and
ratios are known in advance, so the generator's arithmetic is checked against values
worked out here. Tiny run: scripts/bench.sh --tiny with the built binaries; the files
and fields must exist and every ratio must equal ours / baseline recomputed here from
the raw repetitions.
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(REPO, "scripts"))
import bench_report  # noqa: E402

BIN_DIR = None


def gb_entry(run_name, rep, real_time_us, cpu_time_us, threads=1, **counters):
    e = {"name": run_name, "run_name": run_name, "run_type": "iteration", "repetitions": 3,
         "repetition_index": rep, "threads": threads, "iterations": 10,
         "real_time": real_time_us, "cpu_time": cpu_time_us, "time_unit": "us"}
    e.update(counters)
    return e


def write_fixture(run_dir):
    raw = os.path.join(run_dir, "raw")
    os.makedirs(raw)
    ours = "suite/mbes_512x114_60m/ours/cells:2001/real_time/threads:1"
    embree = "suite/mbes_512x114_60m/embree/cells:2001/real_time/threads:1"
    cgal = "suite/mbes_512x114_60m/cgal/cells:2001/real_time/threads:1"
    raster = "suite/mbes_512x114_60m/raster/cells:2001/lp_threads:1/real_time"
    build = "suite/build/embree/cells:2001/iterations:1/repeats:1/manual_time"
    facts = {"rays_per_ping": 58368, "triangles": 8e6}
    benchmarks = []
    # ours: 1000, 1250, 800 pings/s -> median 1000, spread 0.45 (noisy)
    for rep, t in enumerate([1000.0, 800.0, 1250.0]):
        benchmarks.append(gb_entry(ours, rep, t, t / 2, **facts))
    # bare Embree: 4000 pings/s median -> ratio 0.25
    for rep, t in enumerate([250.0, 240.0, 260.0]):
        benchmarks.append(gb_entry(embree, rep, t, t, **facts))
    benchmarks.append({"name": embree + "_median", "run_name": embree, "run_type": "aggregate",
                       "aggregate_name": "median", "real_time": 1.0, "cpu_time": 1.0,
                       "time_unit": "us", "threads": 1})
    # CGAL: 10 pings/s -> ratio 100; raster: 500 pings/s -> ratio 2
    benchmarks.append(gb_entry(cgal, 0, 100000.0, 100000.0, **facts))
    benchmarks.append(gb_entry(raster, 0, 2000.0, 1000.0, **facts))
    benchmarks.append(gb_entry(build, 0, 2.5e6, 2.4e6, build_s=2.5, rss_delta_mb=640.0,
                               triangles=8e6))
    benchmarks.append(gb_entry("BM_Other/8", 0, 50.0, 50.0, items_per_second=123.0))
    with open(os.path.join(raw, "fixture.json"), "w") as f:
        json.dump({"context": {}, "benchmarks": benchmarks}, f)
    with open(os.path.join(raw, "camera_lp2.txt"), "w") as f:
        f.write("camera_bench: llvmpipe, LP_NUM_THREADS=2, 3 frames per median\n"
                "-- terrain 8.0 M triangles (BVH + tiles built in 9.0 s)\n"
                "8.0M     640x480   bare-all      400.00ms    1.00ms    0.00ms    0.00ms   8000000       0     2.5    100.00\n"
                "8.0M     640x480   bare-culled    19.00ms    1.00ms    0.00ms    0.00ms    300000      40    50.0      1.00\n"
                "8.0M     640x480   water-raw      30.00ms    2.00ms    8.00ms    0.00ms    300000      40    25.0      2.00\n"
                "8.0M     640x480   threads      two contexts in two threads: 40.0 fps raw (one: 25.0)\n")
    with open(os.path.join(raw, "manifest.tsv"), "w") as f:
        f.write("# run\tbinary\tstatus\toutput\tnote\n"
                "fixture\tacoustic_suite_bench\tok\tfixture.json\t\n"
                "camera_lp2\tcamera_bench\tok\tcamera_lp2.txt\tLP_NUM_THREADS=2\n")
    with open(os.path.join(run_dir, "machine.json"), "w") as f:
        json.dump({"host": "fixture", "cpu_model": "Test CPU", "cores": 2,
                   "load_average_before": [0.5, 0.5, 0.5], "load_average_after": [0.6, 0.5, 0.5]}, f)


def median_rate(entries):
    unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
    return statistics.median(1.0 / (e["real_time"] * unit[e["time_unit"]]) for e in entries)


class FixtureTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="bench_fixture_")
        write_fixture(self.dir)
        self.assertEqual(bench_report.main([self.dir, "--mode", "tiny"]), 0)
        with open(os.path.join(self.dir, "summary.json")) as f:
            self.summary = json.load(f)

    def tearDown(self):
        shutil.rmtree(self.dir)

    def test_known_medians_and_ratios(self):
        acoustic = [w for w in self.summary["workloads"] if w["workload"] == "mbes_512x114_60m"]
        self.assertEqual(len(acoustic), 1)
        w = acoustic[0]
        self.assertEqual(w["name"], "mbes_512x114_60m/tri:8M/threads:1")
        self.assertAlmostEqual(w["ours_per_s"], 1000.0, places=9)
        self.assertAlmostEqual(w["ours_min_per_s"], 800.0, places=9)
        self.assertAlmostEqual(w["ours_max_per_s"], 1250.0, places=9)
        self.assertTrue(w["noisy"])  # (1250 - 800) / 1000 = 0.45 > 0.25
        self.assertAlmostEqual(w["ours_cpu_bound_per_s"], 2000.0, places=9)
        ratios = {b["name"]: (b["per_s"], b["ratio"]) for b in w["baselines"]}
        self.assertEqual(set(ratios), {"bare_embree", "cgal_aabb", "osmesa_raster"})
        self.assertAlmostEqual(ratios["bare_embree"][0], 4000.0, places=9)
        self.assertAlmostEqual(ratios["bare_embree"][1], 0.25, places=12)
        self.assertAlmostEqual(ratios["cgal_aabb"][1], 100.0, places=9)
        self.assertAlmostEqual(ratios["osmesa_raster"][1], 2.0, places=12)

    def test_camera_table_is_parsed(self):
        cam = [w for w in self.summary["workloads"] if w["workload"] == "camera_640x480"]
        self.assertEqual(len(cam), 1)
        self.assertEqual(cam[0]["threads"], 2)
        self.assertAlmostEqual(cam[0]["ours_per_s"], 25.0)
        self.assertAlmostEqual(cam[0]["two_contexts_per_s"], 40.0)
        ratios = {b["name"]: b["ratio"] for b in cam[0]["baselines"]}
        self.assertAlmostEqual(ratios["bare_llvmpipe"], 10.0)
        self.assertAlmostEqual(ratios["bare_llvmpipe_culled"], 0.5)

    def test_build_components_and_noise(self):
        (build,) = self.summary["scene_build"]
        self.assertEqual((build["impl"], build["triangles"]), ("embree", 8000000))
        self.assertAlmostEqual(build["build_s"], 2.5)
        self.assertAlmostEqual(build["rss_delta_mb"], 640.0)
        names = [c["name"] for c in self.summary["components"]]
        self.assertEqual(names, ["BM_Other/8"])
        # 1 noisy of 4 measurements is not over a quarter; load is under the core count.
        self.assertFalse(self.summary["noise"]["heavy"], self.summary["noise"])
        report = open(os.path.join(self.dir, "report.md")).read()
        self.assertIn("| mbes_512x114_60m (8M tri) | 58,368 | 1 | 1,000 (800–1,250) ⚠ | 0.25 | 100 | 2.00 |",
                      report)


class TinyRunTest(unittest.TestCase):
    def test_tiny_run(self):
        out = tempfile.mkdtemp(prefix="bench_tiny_")
        try:
            proc = subprocess.run(["bash", os.path.join(REPO, "scripts", "bench.sh"), "--tiny",
                                   "--bin-dir", BIN_DIR, "--out", out],
                                  capture_output=True, text=True, timeout=300)
            self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
            for name in ("report.md", "summary.json", "machine.json", "raw/manifest.tsv",
                         "raw/acoustic_suite.json", "raw/cgal_baseline.json",
                         "raw/raster_baseline_lp1.json"):
                self.assertTrue(os.path.isfile(os.path.join(out, name)), name)
            with open(os.path.join(out, "summary.json")) as f:
                summary = json.load(f)
            m = summary["machine"]
            for key in ("cpu_model", "cores", "load_average_before", "load_average_after"):
                self.assertIn(key, m)
            self.assertEqual(len(m["load_average_before"]), 3)
            self.assertIsInstance(summary["noise"]["heavy"], bool)

            # Raw repetitions, regrouped here independently of the generator.
            raw = {}
            for fname in ("acoustic_suite.json", "cgal_baseline.json", "raster_baseline_lp1.json"):
                with open(os.path.join(out, "raw", fname)) as f:
                    for b in json.load(f)["benchmarks"]:
                        if b["run_type"] == "iteration":
                            raw.setdefault(b["run_name"], []).append(b)
            workloads = summary["workloads"]
            # 6 workloads x threads 1 and 2 on one terrain
            self.assertEqual(len(workloads), 12, [w["name"] for w in workloads])
            impl_of = {"bare_embree": "embree", "cgal_aabb": "cgal", "osmesa_raster": "raster"}
            for w in workloads:
                for key in ("name", "ours_per_s", "baselines", "rays_per_ping", "triangles"):
                    self.assertIn(key, w)
                self.assertEqual(w["triangles"], 2 * 160 * 160)
                t = w["threads"]
                base = f"suite/{w['workload']}/%s/cells:161"
                ours = raw[base % "ours" + f"/real_time/threads:{t}"]
                self.assertEqual(len(ours), 2)  # --tiny: 2 repetitions
                self.assertTrue(math.isclose(w["ours_per_s"], median_rate(ours), rel_tol=1e-12))
                names = {b["name"] for b in w["baselines"]}
                expected = {"bare_embree", "cgal_aabb"} | ({"osmesa_raster"} if t == 1 else set())
                self.assertEqual(names, expected, w["name"])
                for b in w["baselines"]:
                    impl = impl_of[b["name"]]
                    key = (base % impl + "/lp_threads:1/real_time" if impl == "raster"
                           else base % impl + f"/real_time/threads:{t}")
                    per_s = median_rate(raw[key])
                    self.assertTrue(math.isclose(b["per_s"], per_s, rel_tol=1e-12), key)
                    self.assertTrue(math.isclose(b["ratio"], w["ours_per_s"] / per_s, rel_tol=1e-12))
                    self.assertGreater(b["ratio"], 0.0)
            builds = {(s["impl"], s["triangles"]) for s in summary["scene_build"]}
            self.assertEqual(builds, {("embree", 51200), ("cgal", 51200), ("raster", 51200)})
            for s in summary["scene_build"]:
                self.assertGreater(s["build_s"], 0.0)

            report = open(os.path.join(out, "report.md")).read()
            self.assertIn("## Headline", report)
            self.assertIn("CPU: ", report)
            if shutil.which("gnuplot"):
                self.assertEqual(summary["plots"]["status"], "ok")
                for png in ("cost_vs_rays.png", "cost_vs_terrain.png", "threads.png",
                            "scene_build.png"):
                    path = os.path.join(out, "plots", png)
                    self.assertTrue(os.path.getsize(path) > 1000, path)
                    with open(path, "rb") as f:
                        self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            else:
                self.assertIn("plots skipped: gnuplot not installed", report)
        finally:
            shutil.rmtree(out)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin-dir", required=True)
    args, rest = ap.parse_known_args()
    BIN_DIR = os.path.abspath(args.bin_dir)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
