"""RenderClient: frames from a render_server (or a farm of them) as NumPy arrays."""

from __future__ import annotations

import itertools
import json
import os
import queue
import threading
from dataclasses import dataclass
from typing import Dict, Iterable, Iterator, Optional, Sequence, Union

import grpc
import numpy as np

from bathyray.errors import BathyrayError
from bathyray.pose import PoseNed, to_pose
from bathyray.results import (CameraFrame, EchoSounderFrame, ImagingSonarFrame, MultibeamFrame,
                              ScanningSonarFrame, SideScanFrame,
                              frame_from_result)
from bathyray.scene import Scene, read_scene
from bathyray.specs import SpecInput, resolve_spec
from bathyray.v1 import (camera_pb2, echo_sounder_pb2, imaging_sonar_pb2, multibeam_pb2,
                         render_service_pb2,
                         render_service_pb2_grpc, side_scan_pb2)

_SERVICE_CONFIG_PATH = os.path.join(os.path.dirname(__file__), "render_service_config.json")
# Upload slices on a stream are numbered apart from the frames.
_UPLOAD_SEQUENCE_BASE = 1 << 62
_NOT_FOUND = grpc.StatusCode.NOT_FOUND.value[0]


@dataclass(frozen=True)
class TlsOptions:
    """TLS to the servers: the CA that signed them, optionally a client certificate
    (mutual TLS) and the name to expect in the server certificate."""
    ca_file: str
    cert_file: Optional[str] = None
    key_file: Optional[str] = None
    server_name: Optional[str] = None


@dataclass
class FrameRequest:
    """One frame to render: a RenderRequest (without its sequence) and its scene."""
    sensor: str
    scene: Scene
    message: render_service_pb2.RenderRequest


def channel_target(address: Union[str, Sequence[str]]) -> tuple:
    """(gRPC target, number of servers) of "host:port", "a:p,b:p" or a list of them: one
    server as given, several as one ipv4: target that round_robin spreads over (as
    dynamics_client's --server)."""
    parts = [address] if isinstance(address, str) else list(address)
    parts = [p.strip() for part in parts for p in part.split(",") if p.strip()]
    if not parts:
        raise BathyrayError("address: empty server list")
    for part in parts:
        host, _, port = part.rpartition(":")
        if not host or not port.isdigit():
            raise BathyrayError(f"address: {part!r} is not host:port")
    if len(parts) == 1:
        return parts[0], 1
    hosts = []
    for part in parts:
        host, _, port = part.rpartition(":")
        host = "127.0.0.1" if host == "localhost" else host
        pieces = host.split(".")
        if len(pieces) != 4 or not all(p.isdigit() and int(p) < 256 for p in pieces):
            raise BathyrayError(f"address: with several servers each must be an IPv4 address, "
                                f"got {part!r} (or give one DNS name with several addresses)")
        hosts.append(f"{host}:{port}")
    return "ipv4:" + ",".join(hosts), len(parts)


def _read(path: Optional[str], what: str) -> Optional[bytes]:
    if path is None:
        return None
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as e:
        raise BathyrayError(f"{what} {path!r}: {e.strerror}") from e


class RenderClient:
    """A client of one render_server or a farm of them.

    ``address`` is ``"host:port"``, ``"a:p,b:p"`` or a list; several servers share the
    frames with gRPC's round_robin policy and retries of UNAVAILABLE, the service config
    of the C++ client (``render_service_config.json``). ``token`` is the farm's bearer
    token (the text of render_server's --token-file); ``tls`` a TlsOptions.
    ``timeout_s`` is the deadline of every call and frame.

    Poses: ``pose_ned=(north_m, east_m, down_m, roll_deg, pitch_deg, yaw_deg)`` of the
    vehicle body B in the NED world W, or ``X_WB`` a 4 x 4 matrix. Specs: see
    ``bathyray.specs``. Seeds: the same request with the same seed gives the same bytes.
    Every failure raises BathyrayError with the gRPC status and the server's message.
    """

    def __init__(self, address: Union[str, Sequence[str]], token: Optional[str] = None,
                 tls: Optional[TlsOptions] = None, timeout_s: float = 120.0) -> None:
        target, self._server_count = channel_target(address)
        with open(_SERVICE_CONFIG_PATH, encoding="utf-8") as f:
            service_config = json.dumps(json.load(f))
        options = [("grpc.service_config", service_config),
                   ("grpc.max_receive_message_length", -1),
                   ("grpc.max_send_message_length", -1),
                   ("grpc.keepalive_time_ms", 10000),
                   ("grpc.keepalive_timeout_ms", 5000),
                   ("grpc.keepalive_permit_without_calls", 1),
                   ("grpc.initial_reconnect_backoff_ms", 200),
                   ("grpc.max_reconnect_backoff_ms", 2000)]
        if tls is None:
            self._channel = grpc.insecure_channel(target, options=options)
        else:
            if tls.server_name:
                options.append(("grpc.ssl_target_name_override", tls.server_name))
            credentials = grpc.ssl_channel_credentials(
                root_certificates=_read(tls.ca_file, "tls.ca_file"),
                private_key=_read(tls.key_file, "tls.key_file"),
                certificate_chain=_read(tls.cert_file, "tls.cert_file"))
            self._channel = grpc.secure_channel(target, credentials, options=options)
        self._stub = render_service_pb2_grpc.RenderServiceStub(self._channel)
        # Frames come back as bytes, parsed here: their packed arrays are read straight
        # from the bytes (bathyray.wire).
        self._raw_calls = {
            name: self._channel.unary_unary(f"/bathyray.v1.RenderService/{name}",
                                            request_serializer=request.SerializeToString,
                                            response_deserializer=None)
            for name, request in (("RenderEchoSounder", echo_sounder_pb2.EchoSounderRequest),
                                  ("RenderSideScan", side_scan_pb2.SideScanRequest),
                                  ("RenderMultibeam", multibeam_pb2.MultibeamRequest),
                                  ("RenderCamera", camera_pb2.CameraRequest),
                                  ("RenderFls", imaging_sonar_pb2.ImagingSonarRequest),
                                  ("RenderScanningSonar", imaging_sonar_pb2.ScanningSonarRequest))}
        self._raw_stream = self._channel.stream_stream(
            "/bathyray.v1.RenderService/RenderStream",
            request_serializer=render_service_pb2.RenderRequest.SerializeToString,
            response_deserializer=None)
        self._metadata = (("authorization", f"Bearer {token}"),) if token else ()
        self._timeout_s = timeout_s
        self._scenes: Dict[str, Scene] = {}
        self.address = target

    # -- lifetime -------------------------------------------------------------------
    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> "RenderClient":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def wait_until_ready(self, timeout_s: float = 10.0) -> None:
        """Waits until a server answers; BathyrayError(UNAVAILABLE) after timeout_s."""
        try:
            grpc.channel_ready_future(self._channel).result(timeout=timeout_s)
        except grpc.FutureTimeoutError as e:
            raise BathyrayError(f"no render server at {self.address} is reachable "
                                f"(waited {timeout_s} s)", grpc.StatusCode.UNAVAILABLE) from e

    # -- scenes ---------------------------------------------------------------------
    def load_scene(self, path: Union[str, os.PathLike]) -> Scene:
        """Uploads a scene file or bare terrain by content hash (UploadScene, 1 MiB
        slices) and returns it; a scene the server holds costs only its upload."""
        scene = read_scene(os.fspath(path))
        self.upload_scene(scene)
        self._scenes[scene.path] = scene
        return scene

    def upload_scene(self, scene: Scene) -> None:
        """Uploads a Scene (its bundle, UploadScene in 1 MiB slices); sets scene.info."""
        try:
            scene.info = self._stub.UploadScene(scene.chunks(), timeout=self._timeout_s,
                                                metadata=self._metadata)
        except grpc.RpcError as e:
            raise BathyrayError.from_rpc(f"UploadScene of {scene.path}", e) from None

    def _scene(self, scene: Union[Scene, str, os.PathLike]) -> Scene:
        if isinstance(scene, Scene):
            return scene
        path = os.fspath(scene)
        return self._scenes[path] if path in self._scenes else self.load_scene(path)

    # -- requests -------------------------------------------------------------------
    def request(self, sensor: str, scene: Union[Scene, str], pose_ned: Optional[PoseNed] = None,
                *, X_WB: Optional[np.ndarray] = None, spec: SpecInput = None, seed: int = 0,
                t_s: float = 0.0, truth: bool = False, depth: bool = False,
                mask: bool = False, preset: str = "", ping_index: int = 0) -> FrameRequest:
        """One frame request of sensor "echo_sounder", "side_scan", "multibeam", "camera",
        "fls", "msis" or "profiler" (for render_many). truth: side-scan and FLS ground
        truth; depth, mask: camera; ping_index: MSIS/profiler ping (sets the head angle);
        preset: an instrument preset the spec is merged over."""
        scene = self._scene(scene)
        resolved = resolve_spec(sensor, spec, truth=truth, preset=preset)
        if sensor == "camera":
            resolved.encoding = camera_pb2.IMAGE_ENCODING_RAW
            if depth:
                resolved.want_depth = True
            if mask:
                resolved.want_mask = True
        message = render_service_pb2.RenderRequest()
        body = getattr(message, self._FIELD.get(sensor, sensor))
        if sensor in ("msis", "profiler"):
            body.ping_index = ping_index
        body.context.scene_id = scene.scene_id
        body.context.vehicle_pose_ned.CopyFrom(to_pose(pose_ned, X_WB))
        body.context.seed = seed
        body.context.t_s = t_s
        body.spec.CopyFrom(resolved)
        return FrameRequest(sensor, scene, message)

    def echo_sounder(self, scene, pose_ned=None, **kwargs) -> EchoSounderFrame:
        """One echo-sounder ping (RenderEchoSounder)."""
        return self._render(self.request("echo_sounder", scene, pose_ned, **kwargs))

    def side_scan(self, scene, pose_ned=None, **kwargs) -> SideScanFrame:
        """One side-scan ping, both channels (RenderSideScan); truth=True adds truth."""
        return self._render(self.request("side_scan", scene, pose_ned, **kwargs))

    def multibeam(self, scene, pose_ned=None, **kwargs) -> MultibeamFrame:
        """One multibeam ping (RenderMultibeam)."""
        return self._render(self.request("multibeam", scene, pose_ned, **kwargs))

    def camera(self, scene, pose_ned=None, **kwargs) -> CameraFrame:
        """One camera frame (RenderCamera), RAW RGB; depth=True, mask=True add those."""
        return self._render(self.request("camera", scene, pose_ned, **kwargs))

    def fls(self, scene, pose_ned=None, **kwargs) -> ImagingSonarFrame:
        """One forward-looking imaging sonar frame (RenderFls); truth=True adds truth."""
        return self._render(self.request("fls", scene, pose_ned, **kwargs))

    def msis(self, scene, pose_ned=None, **kwargs) -> ScanningSonarFrame:
        """One mechanically scanned imaging sonar ping (RenderScanningSonar); ping_index=k."""
        return self._render(self.request("msis", scene, pose_ned, **kwargs))

    def profiler(self, scene, pose_ned=None, **kwargs) -> ScanningSonarFrame:
        """One profiling sonar ping (RenderScanningSonar); ping_index=k."""
        return self._render(self.request("profiler", scene, pose_ned, **kwargs))

    # RenderRequest's oneof field of each sensor (MSIS and profiler share one).
    _FIELD = {"msis": "scanning_sonar", "profiler": "scanning_sonar"}

    _UNARY = {"echo_sounder": ("RenderEchoSounder", EchoSounderFrame,
                               echo_sounder_pb2.EchoSounderResult),
              "side_scan": ("RenderSideScan", SideScanFrame, side_scan_pb2.SideScanResult),
              "multibeam": ("RenderMultibeam", MultibeamFrame, multibeam_pb2.MultibeamResult),
              "camera": ("RenderCamera", CameraFrame, camera_pb2.CameraResult),
              "fls": ("RenderFls", ImagingSonarFrame, imaging_sonar_pb2.ImagingSonarResult),
              "msis": ("RenderScanningSonar", ScanningSonarFrame,
                       imaging_sonar_pb2.ScanningSonarResult),
              "profiler": ("RenderScanningSonar", ScanningSonarFrame,
                           imaging_sonar_pb2.ScanningSonarResult)}

    def _render(self, request: FrameRequest):
        rpc_name, frame_class, result_class = self._UNARY[request.sensor]
        rpc = self._raw_calls[rpc_name]
        body = getattr(request.message, self._FIELD.get(request.sensor, request.sensor))
        # round_robin may send the frame to a server without the scene (NOT_FOUND): load
        # it there and ask again; 2 x servers + 1 attempts reach one that holds it.
        attempts = 2 * self._server_count + 1
        for attempt in itertools.count(1):
            try:
                raw = rpc(body, timeout=self._timeout_s, metadata=self._metadata)
                break
            except grpc.RpcError as e:
                if e.code() != grpc.StatusCode.NOT_FOUND or attempt >= attempts:
                    raise BathyrayError.from_rpc(rpc_name, e) from None
                self.upload_scene(request.scene)
        return frame_class.from_message(result_class.FromString(raw), (raw, 0, len(raw)))

    # -- many frames ----------------------------------------------------------------
    def render_many(self, requests: Iterable[FrameRequest], window: int = 32) -> Iterator:
        """Renders many frames over one RenderStream, up to ``window`` in flight, and
        yields their frames in request order. A server that lacks a frame's scene gets
        the scene on the stream and the frame again. A failed frame raises BathyrayError
        (naming its index) when its turn comes."""
        if window < 1:
            raise BathyrayError(f"window must be >= 1, got {window}")
        outgoing: "queue.Queue" = queue.Queue()
        done = object()

        def messages():
            while True:
                item = outgoing.get()
                if item is done:
                    return
                yield item

        timeout_ms = int(self._timeout_s * 1000)
        try:
            responses = self._raw_stream(messages(), metadata=self._metadata)
        except grpc.RpcError as e:  # pragma: no cover - the call starts lazily
            raise BathyrayError.from_rpc("RenderStream", e) from None
        source = iter(requests)
        sent: Dict[int, FrameRequest] = {}
        results: Dict[int, tuple] = {}
        sends: Dict[int, int] = {}
        upload_sequence = itertools.count(_UPLOAD_SEQUENCE_BASE)
        next_index = 0      # next request to send
        next_yield = 0      # next frame to yield
        exhausted = False
        lock = threading.Lock()

        def send(index: int, request: FrameRequest) -> None:
            message = render_service_pb2.RenderRequest()
            message.CopyFrom(request.message)
            message.sequence = index + 1
            message.timeout_ms = timeout_ms
            sends[index] = sends.get(index, 0) + 1
            outgoing.put(message)

        def upload(scene: Scene) -> None:
            for chunk in scene.chunks():
                outgoing.put(render_service_pb2.RenderRequest(
                    sequence=next(upload_sequence), scene_upload=chunk, timeout_ms=timeout_ms))

        def fill() -> None:
            nonlocal next_index, exhausted
            while not exhausted and len(sent) < window:
                try:
                    request = next(source)
                except StopIteration:
                    exhausted = True
                    break
                if not isinstance(request, FrameRequest):
                    raise BathyrayError(f"render_many: item {next_index} is a "
                                        f"{type(request).__name__}, not a FrameRequest")
                sent[next_index] = request
                send(next_index, request)
                next_index += 1

        try:
            with lock:
                fill()
            if not sent:
                return
            for raw in responses:
                result = render_service_pb2.RenderResult.FromString(raw)
                if result.sequence >= _UPLOAD_SEQUENCE_BASE:
                    if result.status_code != 0:
                        raise BathyrayError.from_status("scene upload on RenderStream",
                                                        result.status_code, result.status_message)
                    continue
                index = result.sequence - 1
                request = sent.get(index)
                if request is None:
                    continue
                if result.status_code == _NOT_FOUND and result.missing_scene_id and sends[index] < 5:
                    upload(request.scene)
                    send(index, request)
                    continue
                del sent[index]
                results[index] = (result, raw)
                while next_yield in results:
                    ready, ready_raw = results.pop(next_yield)
                    if ready.status_code != 0:
                        raise BathyrayError.from_status(f"frame {next_yield}",
                                                        ready.status_code, ready.status_message)
                    yield frame_from_result(ready, ready_raw)
                    next_yield += 1
                fill()
                if exhausted and not sent:
                    break
        except grpc.RpcError as e:
            raise BathyrayError.from_rpc("RenderStream", e) from None
        finally:
            outgoing.put(done)
            responses.cancel()
