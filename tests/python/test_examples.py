"""The examples under python/examples run and produce what they say."""

import os
import subprocess
import sys

from conftest import source_path


def run_example(name, *args):
    return subprocess.run([sys.executable, source_path("python", "examples", name), *args],
                          check=True, capture_output=True, text=True, timeout=300).stdout


def test_side_scan_waterfall_writes_a_png(tmp_path):
    out = os.path.join(tmp_path, "waterfall.png")
    run_example("side_scan_waterfall.py", "--out", out, "--pings", "20")
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_lawnmower_flies_to_the_end_of_the_scenario():
    lines = run_example("lawnmower_env.py").splitlines()
    assert len(lines) >= 29
    assert lines[-1].startswith("t  30.00 s")
