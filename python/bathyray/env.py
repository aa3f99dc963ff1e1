"""Env: a Bathyray vehicle run driven step by step, Gym-style.

``Env(scenario)`` starts ``dynamics_client run --scenario FILE --control-port 0
--control-mode lock-step`` on ``reset()`` and drives its control port
(docs/control-port.md): simulated time advances only by the steps ``step()`` grants, so
the same seed and the same actions give the same observations. The port drives the
scenario's first vehicle.
"""

from __future__ import annotations

import os
import queue
import shutil
import signal
import subprocess
import tempfile
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import grpc
import numpy as np

from bathyray.errors import BathyrayError
from bathyray.programs import find_program, wait_for_port_file
from bathyray.results import frame_from_result
from bathyray.v1 import vehicle_service_pb2, vehicle_service_pb2_grpc

Observation = Dict[str, Any]


class Env:
    """A lock-step vehicle run.

    ``scenario``: a scenario file (docs/command-line.md#scenario-files). ``server``: render
    servers "host:port[,...]" for the rendered sensors (None: the embedded service).
    ``out_dir``: where the run writes its files (None: a temporary folder removed on
    close). ``steps_per_action``: plant steps one ``step()`` grants by default.

    Observation (a dict):
      ``t_s``, ``step``: the simulation time and plant step the run waits at;
      ``state``: the vehicle's true state of the last plant step (``t_s`` of its own, one
      step before ``t_s``; None right after reset): ``position_ned_m`` (3,), ``rpy_rad``
      (roll, pitch, yaw; ZYX), ``nu_B`` (u, v, w m/s, p, q, r rad/s, FRD body);
      ``readings``: per internal sensor its latest row (``t_s``, ``valid``, ``values``
      float64 in the columns of ``columns``, as sensors/NAME.csv);
      ``frames``: per rendered sensor its latest frame (bathyray.results dataclasses) of
      t > 0 (frames arrive when rendered, so a frame may be reported a step or more after
      its own ``t_s``).
    Actions (a dict): ``{"thrusters": {name: command}, "fins": {name: angle_rad}}`` in
    the thrusters' units (Hello: rpm, V or N m), or ``{"autopilot": {"depth_m": ...,
    "heading_rad": ..., "speed_mps": ...}}``; None sends no new command (the vehicle
    keeps obeying the last one). The run's failsafe applies: with the default command
    timeout (1 simulated second) a vehicle without commands stops its actuators.
    """

    def __init__(self, scenario: str, server: Optional[str] = None, out_dir: Optional[str] = None,
                 steps_per_action: int = 1, extra_args: Sequence[str] = (),
                 startup_timeout_s: float = 60.0) -> None:
        if steps_per_action < 1:
            raise BathyrayError(f"steps_per_action must be >= 1, got {steps_per_action}")
        if not os.path.isfile(scenario):
            raise BathyrayError(f"scenario {scenario!r} does not exist")
        self.scenario = scenario
        self.server = server
        self.steps_per_action = steps_per_action
        self._out_dir = out_dir
        self._extra_args = list(extra_args)
        self._startup_timeout_s = startup_timeout_s
        self._process: Optional[subprocess.Popen] = None
        self._channel: Optional[grpc.Channel] = None
        self._folder: Optional[str] = None
        self._commands: "queue.Queue" = queue.Queue()
        self._updates = None
        self._command_id = 0
        self.hello: Optional[vehicle_service_pb2.Hello] = None
        self.done = False

    # -- lifetime -------------------------------------------------------------------
    def reset(self, seed: Optional[int] = None) -> Observation:
        """Starts a new run (the scenario's seed, or ``seed``) and returns the first
        observation, at t = 0."""
        self.close()
        self._folder = tempfile.mkdtemp(prefix="bathyray-env-")
        out_dir = self._out_dir or os.path.join(self._folder, "run")
        port_file = os.path.join(self._folder, "control.port")
        args = [find_program("dynamics_client"), "run", "--scenario", self.scenario,
                "--out", out_dir, "--control-port", "0", "--control-mode", "lock-step",
                "--control-port-file", port_file]
        if seed is not None:
            args += ["--seed", str(int(seed))]
        if self.server:
            args += ["--server", self.server]
        args += self._extra_args
        self._log_path = os.path.join(self._folder, "run.log")
        with open(self._log_path, "wb") as log:
            self._process = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)
        port = wait_for_port_file(self._process, port_file, self._startup_timeout_s,
                                  lambda: f"dynamics_client run ({self._log_tail()})")
        self._channel = grpc.insecure_channel(f"127.0.0.1:{port}")
        stub = vehicle_service_pb2_grpc.VehicleServiceStub(self._channel)
        self._commands = queue.Queue()
        self._updates = stub.Control(self._command_stream())
        self._command_id = 0
        self.done = False
        self._obs = {"t_s": 0.0, "step": 0, "state": None, "readings": {}, "frames": {}}
        self._columns: Dict[str, List[str]] = {}
        self._commands.put(vehicle_service_pb2.ControlMessage(want_frame_payloads=True))
        obs, _ = self._collect()
        return obs

    def step(self, action: Optional[Mapping[str, Any]] = None,
             steps: Optional[int] = None) -> Tuple[Observation, Dict[str, Any]]:
        """Applies ``action`` and lets the run advance ``steps`` plant steps (default
        steps_per_action); returns (observation, info). info: ``t_s``, ``step``,
        ``events`` [(t_s, kind, message)], ``done`` (the run reached its end)."""
        if self._updates is None:
            raise BathyrayError("step() before reset()")
        if self.done:
            raise BathyrayError("the run has ended: call reset()")
        steps = self.steps_per_action if steps is None else int(steps)
        if steps < 1:
            raise BathyrayError(f"steps must be >= 1, got {steps}")
        self._command_id += 1
        message = vehicle_service_pb2.ControlMessage(command_id=self._command_id,
                                                     advance_steps=steps,
                                                     want_frame_payloads=True)
        if action:
            _fill_command(action, message)
        self._commands.put(message)
        return self._collect()

    def close(self) -> None:
        """Stops the run (if running) and removes the temporary folder."""
        if self._updates is not None:
            self._commands.put(None)
            self._updates.cancel()
            self._updates = None
        if self._channel is not None:
            self._channel.close()
            self._channel = None
        if self._process is not None:
            if self._process.poll() is None:
                self._process.send_signal(signal.SIGTERM)
                try:
                    self._process.wait(timeout=10.0)
                except subprocess.TimeoutExpired:
                    self._process.kill()
                    self._process.wait()
            self._process = None
        if self._folder is not None:
            shutil.rmtree(self._folder, ignore_errors=True)
            self._folder = None

    def __enter__(self) -> "Env":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass

    # -- the stream -----------------------------------------------------------------
    def _command_stream(self):
        while True:
            message = self._commands.get()
            if message is None:
                return
            yield message

    def _log_tail(self) -> str:
        try:
            with open(self._log_path, encoding="utf-8", errors="replace") as f:
                return f.read()[-2000:].strip()
        except OSError:
            return ""

    def _collect(self) -> Tuple[Observation, Dict[str, Any]]:
        events: List[Tuple[float, str, str]] = []
        try:
            for update in self._updates:
                kind = update.WhichOneof("update")
                if kind == "hello":
                    self.hello = update.hello
                elif kind == "reading":
                    r = update.reading
                    if r.columns:
                        self._columns[r.sensor] = list(r.columns)
                    self._obs["readings"][r.sensor] = {
                        "t_s": r.t_s, "valid": r.valid,
                        "values": np.array(r.values, dtype=np.float64),
                        "columns": self._columns.get(r.sensor, [])}
                elif kind == "frame":
                    f = update.frame
                    # Frames of t = 0 were requested before this controller asked for
                    # payloads (a race with the connection): always left out, so that
                    # the observations are deterministic.
                    if f.t_s > 0.0 and f.status_code == 0 and f.HasField("payload"):
                        self._obs["frames"][f.sensor] = frame_from_result(f.payload)
                elif kind == "state":
                    s = update.state
                    self._obs["state"] = {
                        "t_s": s.t_s, "position_ned_m": np.array([s.x_m, s.y_m, s.z_m]),
                        "rpy_rad": np.array([s.roll_rad, s.pitch_rad, s.yaw_rad]),
                        "nu_B": np.array(s.nu_B, dtype=np.float64)}
                elif kind == "event":
                    e = update.event
                    events.append((e.t_s, e.kind, e.message))
                    if e.kind == "rejected":
                        raise BathyrayError(f"the control port rejected the command: {e.message}")
                    if e.kind == "end":
                        self.done = True
                        break
                elif kind == "step_ready":
                    self._obs["t_s"] = update.step_ready.t_s
                    self._obs["step"] = update.step_ready.step
                    break
            else:
                self.done = True
        except grpc.RpcError as e:
            raise BathyrayError.from_rpc("control port", e) from None
        obs = {"t_s": self._obs["t_s"], "step": self._obs["step"], "state": self._obs["state"],
               "readings": dict(self._obs["readings"]), "frames": dict(self._obs["frames"])}
        return obs, {"t_s": obs["t_s"], "step": obs["step"], "events": events, "done": self.done}


def _fill_command(action: Mapping[str, Any], message: vehicle_service_pb2.ControlMessage) -> None:
    known = {"thrusters", "fins", "autopilot"}
    unknown = set(action) - known
    if unknown:
        raise BathyrayError(f"action: unknown keys {sorted(unknown)} (known: {sorted(known)})")
    if "autopilot" in action:
        if "thrusters" in action or "fins" in action:
            raise BathyrayError("action: give either autopilot or thrusters/fins, not both")
        autopilot = action["autopilot"]
        for name in ("depth_m", "heading_rad", "speed_mps"):
            if name not in autopilot:
                raise BathyrayError(f"action.autopilot.{name} must be given")
        message.autopilot.depth_m = float(autopilot["depth_m"])
        message.autopilot.heading_rad = float(autopilot["heading_rad"])
        message.autopilot.speed_mps = float(autopilot["speed_mps"])
        return
    for name, value in dict(action.get("thrusters", {})).items():
        message.actuators.thruster_command[name] = float(value)
    for name, value in dict(action.get("fins", {})).items():
        message.actuators.fin_angle_rad[name] = float(value)
