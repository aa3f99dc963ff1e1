"""The imaging sonars and instrument presets from Python: arrays equal the C++ CLI's
output exactly for the same scene, pose, preset/spec and seed."""

import json
import os
import subprocess

import numpy as np
import pytest

import bathyray
from bathyray.programs import find_program
from conftest import source_path

SCENE = source_path("terrains", "sample_bay_scene.yaml")
POSE = (40.0, 100.0, 15.0, 0.0, 0.0, 0.0)


def cli(server, tmp_path, *args):
    out = os.path.join(tmp_path, "out.json")
    pose = ",".join(repr(v) for v in POSE)
    subprocess.run([find_program("dynamics_client"), "render", "--server", server.address,
                    "--scene", SCENE, f"--pose={pose}", "--seed", "5", "--out", out, *args],
                   check=True, capture_output=True)
    with open(out, encoding="utf-8") as f:
        text = f.read()
    return [json.loads(line) for line in text.splitlines() if line.strip()] \
        if text.lstrip().startswith("{") and "\n{" in text else json.loads(text)


def f32(values):
    return np.array(values, dtype=np.float32)


def test_fls_preset_with_truth_equals_cli(server, client, tmp_path):
    expected = cli(server, tmp_path, "--sensor", "fls", "--preset", "oculus_m750d", "--truth")
    got = client.fls(SCENE, pose_ned=POSE, spec="oculus_m750d", seed=5, truth=True)
    assert np.array_equal(got.bearings_rad, np.array(expected["bearings_rad"]))
    assert got.image_db.shape == (len(expected["bearings_rad"]), expected["bin_count"])
    assert np.array_equal(got.image_db.ravel(), f32(expected["image_db"]))
    assert np.array_equal(got.truth_object_id.ravel(),
                          np.array(expected["truth"]["object_id"], dtype=np.uint32))
    assert np.isfinite(got.image_db).all() and got.image_db.max() > got.image_db.min()


def test_a_preset_name_and_a_dict_merged_over_it(server, client, tmp_path):
    spec_file = os.path.join(tmp_path, "fls_spec.json")
    with open(spec_file, "w", encoding="utf-8") as f:
        json.dump({"max_range_m": 30.0}, f)
    expected = cli(server, tmp_path, "--sensor", "fls", "--preset", "oculus_m750d", "--spec", spec_file)
    got = client.fls(SCENE, pose_ned=POSE, preset="oculus_m750d", spec={"max_range_m": 30.0}, seed=5)
    assert got.bin_size_m * got.image_db.shape[1] == pytest.approx(30.0, abs=got.bin_size_m)
    assert np.array_equal(got.image_db.ravel(), f32(expected["image_db"]))


@pytest.mark.parametrize("sensor,preset", [("msis", "ping360"), ("profiler", "imagenex_881l_profiler")])
def test_scanning_sonar_pings_equal_cli(server, client, tmp_path, sensor, preset):
    expected = cli(server, tmp_path, "--sensor", sensor, "--preset", preset, "--pings", "3")
    expected = expected if isinstance(expected, list) else [expected]
    assert len(expected) == 3
    for k, ping in enumerate(expected):
        got = getattr(client, sensor)(SCENE, pose_ned=POSE, spec=preset, seed=5, ping_index=k)
        assert got.ping_index == k
        assert got.head_angle_rad == ping["head_angle_rad"]
        assert np.array_equal(got.echo_db, f32(ping["echo_db"]))
        assert got.detected == ping["detected"]


def test_an_unknown_preset_is_named(client):
    with pytest.raises(bathyray.BathyrayError, match="no_such_sonar"):
        client.fls(SCENE, pose_ned=POSE, spec="no_such_sonar")
