"""Sensor specs: what ``spec=`` means.

``spec`` is ``None`` (the sensor's documented default), a dict of the spec message's
fields (protobuf JSON names, e.g. ``{"samples_per_channel": 1024}``), the path of a
YAML/JSON spec file, the name of an instrument preset (``"oculus_m750d"``: a name of
``dynamics_client presets``, not an existing file), or a spec message. ``preset=`` names a
preset to merge a dict or file over. Dicts and files are merged over the default (or the
preset) by ``dynamics_client spec``, the rule ``dynamics_client render --spec [--preset]``
applies (for the camera, lamps given replace the default pair). Resolved specs are cached
per content.
"""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Dict, Mapping, Tuple, Union

from google.protobuf import message as protobuf_message

from bathyray.errors import BathyrayError
from bathyray.programs import run_tool
from bathyray.v1 import (camera_pb2, echo_sounder_pb2, imaging_sonar_pb2, multibeam_pb2,
                         side_scan_pb2)

SpecInput = Union[None, str, os.PathLike, Mapping[str, Any], protobuf_message.Message]

# Sensor name in the API -> (dynamics_client --sensor word, spec message class).
SENSOR_KINDS = {
    "echo_sounder": ("echo", echo_sounder_pb2.EchoSounderSpec),
    "side_scan": ("sss", side_scan_pb2.SideScanSpec),
    "multibeam": ("mbes", multibeam_pb2.MultibeamSpec),
    "camera": ("camera", camera_pb2.CameraSpec),
    "fls": ("fls", imaging_sonar_pb2.ImagingSonarSpec),
    "msis": ("msis", imaging_sonar_pb2.ScanningSonarSpec),
    "profiler": ("profiler", imaging_sonar_pb2.ScanningSonarSpec),
}

_cache: Dict[Tuple[str, str, bool, str], bytes] = {}


def _is_preset_name(spec: Any) -> bool:
    return (isinstance(spec, str) and not os.path.exists(spec) and spec.replace("_", "").isalnum()
            and not spec.endswith((".yaml", ".yml", ".json")))


def resolve_spec(sensor: str, spec: SpecInput = None, truth: bool = False,
                 preset: str = ""):
    """The spec message the C++ ``render`` would send for this sensor and spec."""
    if _is_preset_name(spec):
        if preset:
            raise BathyrayError(f"spec {spec!r} names a preset and preset={preset!r} another")
        spec, preset = None, spec
    if sensor not in SENSOR_KINDS:
        raise BathyrayError(f"unknown sensor {sensor!r} (known: {', '.join(SENSOR_KINDS)})")
    word, spec_class = SENSOR_KINDS[sensor]
    if isinstance(spec, protobuf_message.Message):
        if not isinstance(spec, spec_class):
            raise BathyrayError(f"spec for {sensor} must be a {spec_class.__name__}, "
                                f"got a {type(spec).__name__}")
        result = spec_class()
        result.CopyFrom(spec)
        if truth and sensor == "side_scan":
            result.ground_truth = True
        if truth and sensor == "fls":
            result.truth = True
        return result
    if spec is None:
        key = (word, "", truth, preset)
    elif isinstance(spec, Mapping):
        key = (word, "dict:" + json.dumps(spec, sort_keys=True), truth, preset)
    else:
        path = os.fspath(spec)
        if not os.path.isfile(path):
            raise BathyrayError(f"spec file {path!r} does not exist")
        stat = os.stat(path)
        key = (word, f"file:{os.path.abspath(path)}:{stat.st_mtime_ns}:{stat.st_size}", truth,
               preset)
    if key not in _cache:
        _cache[key] = _run_spec_tool(word, spec, truth, preset)
    result = spec_class()
    result.ParseFromString(_cache[key])
    return result


def _run_spec_tool(word: str, spec: SpecInput, truth: bool, preset: str) -> bytes:
    with tempfile.TemporaryDirectory(prefix="bathyray-spec-") as folder:
        args = ["spec", "--sensor", word, "--out", os.path.join(folder, "spec.pb")]
        if isinstance(spec, Mapping):
            spec_file = os.path.join(folder, "spec.json")
            with open(spec_file, "w", encoding="utf-8") as out:
                json.dump(spec, out)
            args += ["--spec", spec_file]
        elif spec is not None:
            args += ["--spec", os.fspath(spec)]
        if truth:
            args.append("--truth")
        if preset:
            args += ["--preset", preset]
        run_tool("dynamics_client", args, "spec")
        with open(os.path.join(folder, "spec.pb"), "rb") as resolved:
            return resolved.read()
