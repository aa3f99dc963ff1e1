"""For the same scene, pose, spec and seed, the package's arrays equal the C++ CLI's
output exactly (dynamics_client render --server ... writes the result as JSON)."""

import json
import os
import subprocess

import numpy as np
import pytest

import bathyray
from bathyray.programs import find_program
from conftest import source_path

SCENE = source_path("terrains", "sample_bay_scene.yaml")
POSE = (50.0, 100.0, 15.0, 1.5, -2.0, 33.0)
SEED = 7


def cli_render(server, tmp_path, sensor, *extra):
    out = os.path.join(tmp_path, f"{sensor}.json")
    pose = ",".join(repr(v) for v in POSE)
    subprocess.run([find_program("dynamics_client"), "render", "--server", server.address,
                    "--scene", SCENE, "--sensor", sensor, f"--pose={pose}", "--seed", str(SEED),
                    "--out", out, *extra], check=True, capture_output=True)
    if out.endswith(".json"):
        with open(out, encoding="utf-8") as f:
            return json.load(f)
    return out


def f32(values):
    return np.array(values, dtype=np.float32)


def test_echo_sounder_equals_cli(server, client, tmp_path):
    expected = cli_render(server, tmp_path, "echo")
    got = client.echo_sounder(SCENE, pose_ned=POSE, seed=SEED)
    assert got.has_return == expected["has_return"]
    assert got.range_m == expected["range_m"]
    assert got.two_way_travel_time_s == expected["two_way_travel_time_s"]
    assert np.array_equal(got.hit_ned_m, np.array(expected["hit_ned_m"]))
    assert np.array_equal(got.envelope, f32(expected["envelope"]))
    assert got.rays_hit == expected["rays_hit"]
    assert got.object_id == expected["object_id"]


def test_side_scan_with_truth_equals_cli(server, client, tmp_path):
    expected = cli_render(server, tmp_path, "sss", "--truth")
    got = client.side_scan(SCENE, pose_ned=POSE, seed=SEED, truth=True)
    assert got.sample_spacing_m == expected["sample_spacing_m"]
    assert got.port.dtype == np.float32 and got.port.size == 2048
    assert np.array_equal(got.port, f32(expected["port"]))
    assert np.array_equal(got.starboard, f32(expected["starboard"]))
    assert np.array_equal(got.port_quantised, np.array(expected["port_quantised"], dtype=np.uint32))
    truth = expected["truth"]["starboard"]
    assert np.array_equal(got.starboard_truth.object_id,
                          np.array([s["object_id"] for s in truth], dtype=np.uint32))
    hits = np.array([s["hit_ned_m"] if s["hit_ned_m"] else [np.nan] * 3 for s in truth])
    assert np.array_equal(got.starboard_truth.hit_ned_m, hits, equal_nan=True)
    assert np.array_equal(got.starboard_truth.grazing_angle_rad,
                          f32([s["grazing_angle_rad"] for s in truth]))
    # Something was seen, so the comparison is not of two empty pings.
    assert np.isfinite(got.starboard_truth.hit_ned_m).any()


def test_multibeam_with_spec_file_and_dict_equals_cli(server, client, tmp_path):
    spec = {"beam_count": 64, "swath_angle_rad": 1.9, "water_column": True}
    spec_file = os.path.join(tmp_path, "mbes_spec.json")
    with open(spec_file, "w", encoding="utf-8") as f:
        json.dump(spec, f)
    expected = cli_render(server, tmp_path, "mbes", "--spec", spec_file)
    for given in (spec, spec_file):
        got = client.multibeam(SCENE, pose_ned=POSE, seed=SEED, spec=given)
        beams = expected["beams"]
        assert len(got.beams) == len(beams) == 64
        assert np.array_equal(got.beams["range_m"], np.array([b["range_m"] for b in beams]))
        assert np.array_equal(got.beams["intensity_db"], f32([b["intensity_db"] for b in beams]))
        assert np.array_equal(got.beams["valid"], np.array([b["valid"] for b in beams]))
        ned = np.array([b["point_ned_m"] if b["point_ned_m"] else [np.nan] * 3 for b in beams])
        assert np.array_equal(got.beams["point_ned_m"], ned, equal_nan=True)
        assert got.beams["valid"].sum() > 32
        assert got.water_column_db.shape == (64, expected["bin_count"])
        assert np.array_equal(got.water_column_db.ravel(), f32(expected["water_column_db"]))


def test_camera_equals_cli_png(server, client, tmp_path):
    from PIL import Image as pil  # python3-pil (install-deps) reads the CLI's PNG
    spec = {"width_px": 160, "height_px": 120}
    spec_file = os.path.join(tmp_path, "camera_spec.json")
    with open(spec_file, "w", encoding="utf-8") as f:
        json.dump(spec, f)
    png = os.path.join(tmp_path, "frame.png")
    mask = os.path.join(tmp_path, "mask.png")
    pose = ",".join(repr(v) for v in (50.0, 100.0, 19.5, 0.0, 0.0, 0.0))
    subprocess.run([find_program("dynamics_client"), "render", "--server", server.address,
                    "--scene", SCENE, "--sensor", "camera", f"--pose={pose}", "--seed", "3",
                    "--spec", spec_file, "--out", png, "--mask", mask],
                   check=True, capture_output=True)
    got = client.camera(SCENE, pose_ned=(50.0, 100.0, 19.5, 0.0, 0.0, 0.0), seed=3, spec=spec,
                        mask=True, depth=True)
    assert got.rgb.shape == (120, 160, 3) and got.rgb.dtype == np.uint8
    assert np.array_equal(got.rgb, np.asarray(pil.open(png).convert("RGB")))
    assert np.array_equal(got.mask, np.asarray(pil.open(mask)).astype(np.uint16))
    assert got.depth.dtype == np.float32 and (got.depth > 0).any()


def test_matrix_pose_gives_the_same_frame_within_rounding(client):
    pose = bathyray.pose_from_ned(POSE)
    X_WB = bathyray.matrix_from_pose(pose)
    by_euler = client.echo_sounder(SCENE, pose_ned=POSE, seed=SEED)
    by_matrix = client.echo_sounder(SCENE, X_WB=X_WB, seed=SEED)
    assert by_matrix.range_m == pytest.approx(by_euler.range_m, abs=1e-6)
