"""Frames as NumPy arrays.

Every frame keeps the result message it came from in ``message`` (all fields, in the
units and frames of the ``.proto`` comments); the arrays are copies of its repeated
fields with the dtype of the wire: ``float`` fields are ``float32``, ``double`` fields
``float64``. NED world frame W (north, east, down, metres), FRD body frame B.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from bathyray import wire
from bathyray.pose import matrix_from_pose
from bathyray.v1 import (camera_pb2, echo_sounder_pb2, imaging_sonar_pb2, multibeam_pb2,
                         side_scan_pb2)


# The serialized result message a frame was parsed from, when the caller has it:
# (bytes, start, end). Its packed fields are then read from the bytes (bathyray.wire).
Wire = Optional[tuple]


def _array(values, dtype) -> np.ndarray:
    """A repeated scalar field as an array (np.fromiter: about twice np.array's speed)."""
    return np.fromiter(values, dtype=dtype, count=len(values))


class _Packed:
    """Packed repeated fields of one serialized message, or of its parsed form."""

    def __init__(self, message, raw: Wire) -> None:
        self._message = message
        self._raw = raw
        self._spans = wire.length_delimited(*raw) if raw is not None else None

    def floats(self, name: str, number: int, dtype: str = "<f4") -> np.ndarray:
        if self._raw is None:
            return _array(getattr(self._message, name), np.dtype(dtype).newbyteorder("="))
        return wire.packed_fixed(self._raw[0], self._spans.get(number, []), dtype)

    def varints(self, name: str, number: int, dtype) -> np.ndarray:
        if self._raw is None:
            return _array(getattr(self._message, name), dtype)
        return wire.packed_varint(self._raw[0], self._spans.get(number, []), dtype)


@dataclass
class EchoSounderFrame:
    """One echo-sounder ping."""
    t_s: float
    has_return: bool
    range_m: float                 # first-return slant range, m (meaningful with has_return)
    two_way_travel_time_s: float
    hit_ned_m: np.ndarray          # (3,) [north, east, down] m; empty without a return
    object_id: int                 # 0 = seabed
    envelope: np.ndarray           # float32 per range bin
    bin_size_m: float
    rays_traced: int
    rays_hit: int
    X_WS: np.ndarray               # 4 x 4 pose of the transducer in NED
    message: echo_sounder_pb2.EchoSounderResult = field(repr=False)

    @classmethod
    def from_message(cls, m: echo_sounder_pb2.EchoSounderResult,
                     raw: Wire = None) -> "EchoSounderFrame":
        packed = _Packed(m, raw)
        return cls(m.t_s, m.has_return, m.range_m,
                   m.two_way_travel_time_s, packed.floats("hit_ned_m", 5, "<f8"),
                   m.object_id, packed.floats("envelope", 7), m.bin_size_m,
                   m.rays_traced, m.rays_hit, matrix_from_pose(m.sensor_pose_ned), m)


@dataclass
class SideScanTruth:
    """Per-sample truth of one channel: the strongest ray of each sample."""
    hit_ned_m: np.ndarray          # (samples, 3) NED m; NaN rows where nothing was hit
    object_id: np.ndarray          # uint32 (samples,), 0 = seabed
    grazing_angle_rad: np.ndarray  # float32 (samples,)

    @classmethod
    def from_messages(cls, samples) -> "SideScanTruth":
        n = len(samples)
        hits = np.full((n, 3), np.nan)
        ids = np.zeros(n, dtype=np.uint32)
        grazing = np.zeros(n, dtype=np.float32)
        for k, s in enumerate(samples):
            if len(s.hit_ned_m) == 3:
                hits[k] = s.hit_ned_m
            ids[k] = s.object_id
            grazing[k] = s.grazing_angle_rad
        return cls(hits, ids, grazing)


@dataclass
class SideScanFrame:
    """One side-scan ping, both channels; index 0 at the transducer.

    ``port_quantised``/``starboard_quantised`` (uint32, the spec's quantisation) and the
    transducer poses ``X_WS_port``/``X_WS_starboard`` (4 x 4, NED) are decoded on first
    use: a dataset loop that reads only the dB channels does not pay for them."""
    t_s: float
    sample_spacing_m: float        # slant range per sample: sample k is [k, k+1) * spacing
    port: np.ndarray               # float32 dB re 1 uPa after TVG
    starboard: np.ndarray
    port_truth: Optional[SideScanTruth]       # with truth=True
    starboard_truth: Optional[SideScanTruth]
    rays_traced: int
    message: side_scan_pb2.SideScanResult = field(repr=False)
    _packed: "_Packed" = field(repr=False, compare=False, default=None)

    @property
    def port_quantised(self) -> np.ndarray:
        return self._lazy("port_quantised", lambda: self._packed.varints("port_quantised", 5, np.uint32))

    @property
    def starboard_quantised(self) -> np.ndarray:
        return self._lazy("starboard_quantised",
                          lambda: self._packed.varints("starboard_quantised", 6, np.uint32))

    @property
    def X_WS_port(self) -> np.ndarray:
        return self._lazy("X_WS_port", lambda: matrix_from_pose(self.message.port_pose_ned))

    @property
    def X_WS_starboard(self) -> np.ndarray:
        return self._lazy("X_WS_starboard", lambda: matrix_from_pose(self.message.starboard_pose_ned))

    def _lazy(self, name: str, make):
        cache = self.__dict__.setdefault("_cache", {})
        if name not in cache:
            cache[name] = make()
        return cache[name]

    @classmethod
    def from_message(cls, m: side_scan_pb2.SideScanResult, raw: Wire = None) -> "SideScanFrame":
        has_truth = m.HasField("truth")
        packed = _Packed(m, raw)
        return cls(m.t_s, m.sample_spacing_m, packed.floats("port", 3),
                   packed.floats("starboard", 4),
                   SideScanTruth.from_messages(m.truth.port) if has_truth else None,
                   SideScanTruth.from_messages(m.truth.starboard) if has_truth else None,
                   m.rays_traced, m, packed)


# One row per beam.
MULTIBEAM_BEAM_DTYPE = np.dtype([
    ("angle_rad", np.float64),            # across-track angle in the sensor frame
    ("range_m", np.float64),              # slant range of the detection
    ("two_way_travel_time_s", np.float64),
    ("point_body_m", np.float64, (3,)),   # detection in the body frame B (FRD), m
    ("point_ned_m", np.float64, (3,)),    # detection in NED, m
    ("intensity_db", np.float32),
    ("valid", np.bool_),
    ("quality", np.uint32),
    ("object_id", np.uint32),             # 0 = seabed
])


@dataclass
class MultibeamFrame:
    """One multibeam ping."""
    t_s: float
    beams: np.ndarray              # structured, MULTIBEAM_BEAM_DTYPE; NaN points when invalid
    bin_size_m: float
    water_column_db: np.ndarray    # float32 (beams, bins) when the spec asks for it, else (0, 0)
    X_WS: np.ndarray
    rays_traced: int
    message: multibeam_pb2.MultibeamResult = field(repr=False)

    @classmethod
    def from_message(cls, m: multibeam_pb2.MultibeamResult, raw: Wire = None) -> "MultibeamFrame":
        beams = np.zeros(len(m.beams), dtype=MULTIBEAM_BEAM_DTYPE)
        for k, b in enumerate(m.beams):
            body = b.point_body_m if len(b.point_body_m) == 3 else (np.nan,) * 3
            ned = b.point_ned_m if len(b.point_ned_m) == 3 else (np.nan,) * 3
            beams[k] = (b.angle_rad, b.range_m, b.two_way_travel_time_s, body, ned,
                        b.intensity_db, b.valid, b.quality, b.object_id)
        water = _Packed(m, raw).floats("water_column_db", 5)
        water = water.reshape(len(m.beams), m.bin_count) if water.size else np.zeros((0, 0), np.float32)
        return cls(m.t_s, beams, m.bin_size_m, water, matrix_from_pose(m.sensor_pose_ned),
                   m.rays_traced, m)


@dataclass
class CameraFrame:
    """One camera frame, rows top-down."""
    t_s: float
    rgb: Optional[np.ndarray]      # uint8 (height, width, 3); None when the frame came encoded
    depth: Optional[np.ndarray]    # float32 (height, width) m along the optical axis; 0 = nothing
    mask: Optional[np.ndarray]     # uint16 (height, width) object id; 0 seabed, 65535 open water
    X_WC: np.ndarray               # 4 x 4 pose of the optical frame in NED
    message: camera_pb2.CameraResult = field(repr=False)  # .image: PNG/JPEG bytes if encoded

    @classmethod
    def from_message(cls, m: camera_pb2.CameraResult, raw: Wire = None) -> "CameraFrame":
        h, w = m.height_px, m.width_px
        # RenderClient asks for RAW; a run's frames (Env) come as the scenario encodes them.
        rgb = (np.frombuffer(m.image, dtype=np.uint8).reshape(h, w, 3)
               if m.encoding == camera_pb2.IMAGE_ENCODING_RAW else None)
        depth = np.frombuffer(m.depth, dtype="<f4").reshape(h, w) if m.depth else None
        mask = np.frombuffer(m.mask, dtype="<u2").reshape(h, w) if m.mask else None
        return cls(m.t_s, rgb, depth, mask, matrix_from_pose(m.camera_pose_ned), m)


@dataclass
class ImagingSonarFrame:
    """One forward-looking imaging sonar frame: beams x range bins, row-major by beam."""
    t_s: float
    bearings_rad: np.ndarray       # float64 (beams,), about the sensor's z axis, + to starboard
    bin_size_m: float              # bin k covers [k, k+1) * bin_size_m of range
    image_db: np.ndarray           # float32 (beams, bins), dB after TVG and gain
    truth_object_id: Optional[np.ndarray]      # uint32 (beams, bins) with truth; 0 seabed
    truth_elevation_rad: Optional[np.ndarray]  # float32 (beams, bins): mean elevation of the echoes
    X_WS: np.ndarray
    rays_traced: int
    message: imaging_sonar_pb2.ImagingSonarResult = field(repr=False)

    @classmethod
    def from_message(cls, m: imaging_sonar_pb2.ImagingSonarResult,
                     raw: Wire = None) -> "ImagingSonarFrame":
        packed = _Packed(m, raw)
        beams = len(m.bearings_rad)
        shape = (beams, m.bin_count)
        image = packed.floats("image_db", 5).reshape(shape) if beams else np.zeros((0, 0), np.float32)
        has_truth = m.HasField("truth") and len(m.truth.object_id) > 0
        ids = _array(m.truth.object_id, np.uint32).reshape(shape) if has_truth else None
        elevation = _array(m.truth.elevation_rad, np.float32).reshape(shape) if has_truth else None
        return cls(m.t_s, packed.floats("bearings_rad", 2, "<f8"), m.bin_size_m, image, ids,
                   elevation, matrix_from_pose(m.sensor_pose_ned), m.rays_traced, m)


@dataclass
class ScanningSonarFrame:
    """One ping of a mechanically scanned head (MSIS or profiler)."""
    t_s: float
    ping_index: int
    head_angle_rad: float          # the head's angle at this ping
    bin_size_m: float
    echo_db: np.ndarray            # float32 (bins,)
    detected: bool                 # the profiler's first return, when one stood out
    first_return_range_m: float
    first_return_ned_m: np.ndarray  # (3,) NED m; empty without a detection
    X_WS: np.ndarray
    rays_traced: int
    message: imaging_sonar_pb2.ScanningSonarResult = field(repr=False)

    @classmethod
    def from_message(cls, m: imaging_sonar_pb2.ScanningSonarResult,
                     raw: Wire = None) -> "ScanningSonarFrame":
        packed = _Packed(m, raw)
        return cls(m.t_s, m.ping_index, m.head_angle_rad, m.bin_size_m, packed.floats("echo_db", 6),
                   m.detected, m.first_return_range_m, packed.floats("first_return_ned_m", 9, "<f8"),
                   matrix_from_pose(m.sensor_pose_ned), m.rays_traced, m)


_FRAMES = {"echo_sounder": (EchoSounderFrame, 4), "side_scan": (SideScanFrame, 5),
           "multibeam": (MultibeamFrame, 6), "camera": (CameraFrame, 7),
           "fls": (ImagingSonarFrame, 10), "scanning_sonar": (ScanningSonarFrame, 11)}


def frame_from_result(result, raw: Optional[bytes] = None) -> object:
    """The frame of a RenderResult (the stream's answer), by its sensor; raw: the bytes
    result was parsed from (faster arrays)."""
    kind = result.WhichOneof("sensor")
    frame_class, number = _FRAMES[kind]
    sub = None
    if raw is not None:
        spans = wire.length_delimited(raw).get(number)
        sub = (raw, spans[-1][0], spans[-1][1]) if spans else None
    return frame_class.from_message(getattr(result, kind), sub)
