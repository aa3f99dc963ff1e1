"""render_many: many frames over one RenderStream, in request order, equal to the
same frames rendered one by one (batched == single); a server without the scene gets
it on the stream."""

import numpy as np

import bathyray
from conftest import source_path

SCENE = source_path("terrains", "sample_bay_scene.yaml")


def poses(n):
    return [(40.0 + 2.0 * k, 100.0, 15.0, 0.0, 0.0, 10.0 * k) for k in range(n)]


def test_render_many_equals_single_frames_in_order(client):
    spec = {"samples_per_channel": 512}
    requests = [client.request("side_scan", SCENE, pose, spec=spec, seed=k)
                for k, pose in enumerate(poses(40))]
    many = list(client.render_many(requests, window=8))
    assert len(many) == 40
    for k in (0, 13, 39):
        single = client.side_scan(SCENE, pose_ned=poses(40)[k], spec=spec, seed=k)
        assert np.array_equal(many[k].port, single.port)
        assert np.array_equal(many[k].starboard, single.starboard)
    # Different poses give different pings: the order is the requests'.
    assert not np.array_equal(many[0].port, many[1].port)


def test_render_many_mixes_sensors(client):
    requests = [client.request("echo_sounder", SCENE, poses(1)[0]),
                client.request("multibeam", SCENE, poses(1)[0], spec={"beam_count": 16})]
    echo, mbes = client.render_many(requests)
    assert isinstance(echo, bathyray.EchoSounderFrame) and echo.has_return
    assert isinstance(mbes, bathyray.MultibeamFrame) and len(mbes.beams) == 16


def test_a_server_without_the_scene_gets_it_on_the_stream(client):
    requests = [client.request("echo_sounder", SCENE, pose, seed=1) for pose in poses(5)]
    with bathyray.local_server() as other, bathyray.RenderClient(other.address) as fresh:
        frames = list(fresh.render_many(requests))
    expected = list(client.render_many(requests))
    assert [f.range_m for f in frames] == [f.range_m for f in expected]
