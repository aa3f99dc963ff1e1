"""Errors: one exception type with the gRPC status and the server's field-naming
message; deadlines; the local server's lifetime."""

import socket
import time

import grpc
import pytest

import bathyray
from conftest import source_path

SCENE = source_path("terrains", "sample_bay_scene.yaml")


def test_a_bad_field_names_the_field(client):
    with pytest.raises(bathyray.BathyrayError) as caught:
        client.side_scan(SCENE, pose_ned=(50, 100, 15, 0, 0, 0), spec={"max_range_m": -5})
    assert caught.value.code == grpc.StatusCode.INVALID_ARGUMENT
    assert "max_range_m" in caught.value.details
    assert "-5" in caught.value.details


def test_an_unknown_spec_field_names_the_field(client):
    with pytest.raises(bathyray.BathyrayError) as caught:
        client.side_scan(SCENE, pose_ned=(50, 100, 15, 0, 0, 0), spec={"max_rnage_m": 5})
    assert "max_rnage_m" in str(caught.value)


def test_a_bad_pose_is_refused_before_sending(client):
    with pytest.raises(ValueError, match="pose_ned"):
        client.echo_sounder(SCENE, pose_ned=(1, 2, 3))
    with pytest.raises(ValueError, match="pose_ned"):
        client.echo_sounder(SCENE, pose_ned=(1, 2, float("nan"), 0, 0, 0))


def test_a_missing_scene_file_names_it(client):
    with pytest.raises(bathyray.BathyrayError, match="no_such_scene.yaml"):
        client.load_scene("no_such_scene.yaml")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_an_unreachable_server_fails_within_the_deadline():
    with bathyray.RenderClient(f"127.0.0.1:{free_port()}", timeout_s=2.0) as client:
        scene = bathyray.scene.read_scene(SCENE)
        start = time.monotonic()
        with pytest.raises(bathyray.BathyrayError) as caught:
            client.upload_scene(scene)  # the first call a frame makes
        elapsed = time.monotonic() - start
    assert caught.value.code in (grpc.StatusCode.UNAVAILABLE, grpc.StatusCode.DEADLINE_EXCEEDED)
    assert elapsed < 2.0 + 3.0  # the deadline, plus process slack on a loaded machine


def connectable(port):
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def test_the_local_server_is_gone_after_the_block():
    with bathyray.local_server() as server:
        assert server.process.poll() is None and connectable(server.port)
    assert server.process.poll() is not None
    assert not connectable(server.port)


def test_the_local_server_is_gone_when_the_block_raises():
    with pytest.raises(RuntimeError, match="body failed"):
        with bathyray.local_server() as server:
            assert connectable(server.port)
            raise RuntimeError("body failed")
    assert server.process.poll() is not None
    assert not connectable(server.port)
