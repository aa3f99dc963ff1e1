"""Bathyray from Python: the render farm and the vehicle, with NumPy arrays.

    import bathyray
    with bathyray.local_server() as server, bathyray.RenderClient(server.address) as client:
        scene = client.load_scene("terrains/sample_bay_scene.yaml")
        ping = client.side_scan(scene, pose_ned=(50, 100, 15, 0, 0, 0), seed=1)
        ping.port, ping.starboard          # float32 dB, index 0 at the transducer

Frames: NED world (north, east, down, metres), FRD body; angles in degrees where a
person types them (pose_ned), radians in results. See docs/python.md.
"""

from bathyray.client import FrameRequest, RenderClient, TlsOptions
from bathyray.env import Env
from bathyray.errors import BathyrayError
from bathyray.local_server import LocalServer, local_server
from bathyray.pose import matrix_from_pose, pose_from_matrix, pose_from_ned
from bathyray.results import (MULTIBEAM_BEAM_DTYPE, CameraFrame, EchoSounderFrame,
                              ImagingSonarFrame, MultibeamFrame, ScanningSonarFrame,
                              SideScanFrame, SideScanTruth)
from bathyray.scene import Scene
from bathyray.specs import resolve_spec

__all__ = [
    "BathyrayError", "CameraFrame", "EchoSounderFrame", "Env", "FrameRequest",
    "ImagingSonarFrame", "LocalServer", "ScanningSonarFrame",
    "MULTIBEAM_BEAM_DTYPE", "MultibeamFrame", "RenderClient", "Scene", "SideScanFrame",
    "SideScanTruth", "TlsOptions", "local_server", "matrix_from_pose", "pose_from_matrix",
    "pose_from_ned", "resolve_spec",
]
