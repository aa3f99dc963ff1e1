"""Env: the lock-step control port from Python; same seed and actions, same
observations; a step advances simulated time by the configured step."""

import numpy as np
import pytest

import bathyray
from conftest import source_path

SCENARIO = source_path("tests", "python", "data", "env_remus.yaml")
ACTION = {"thrusters": {"propeller": 1200.0}, "fins": {"rudder": 0.1, "stern": -0.05}}


def fly(seed, steps=12):
    trace = []
    with bathyray.Env(SCENARIO, steps_per_action=10) as env:
        obs = env.reset(seed=seed)
        trace.append(obs)
        for _ in range(steps):
            obs, info = env.step(ACTION)
            trace.append(obs)
        step_s = env.hello.step_s
    return trace, step_s


def flatten(obs):
    values = [obs["t_s"], obs["step"]]
    if obs["state"] is not None:
        values += list(obs["state"]["position_ned_m"]) + list(obs["state"]["nu_B"])
    for name in sorted(obs["readings"]):
        values += list(obs["readings"][name]["values"])
    for name in sorted(obs["frames"]):
        frame = obs["frames"][name]
        values += [frame.range_m] + list(frame.envelope)
    return np.array(values, dtype=np.float64)


def test_same_seed_same_actions_same_observations():
    first, step_s = fly(seed=4)
    second, _ = fly(seed=4)
    assert len(first) == len(second) == 13
    for a, b in zip(first, second):
        assert np.array_equal(flatten(a), flatten(b), equal_nan=True)
    # Another seed changes the noisy readings.
    other, _ = fly(seed=5, steps=3)
    assert not np.array_equal(flatten(first[3]), flatten(other[3]), equal_nan=True)


def test_a_step_advances_time_by_the_configured_steps():
    with bathyray.Env(SCENARIO, steps_per_action=10) as env:
        obs = env.reset()
        assert obs["t_s"] == 0.0 and obs["step"] == 0
        assert "imu" in obs["readings"] and "depth" in obs["readings"]
        step_s = env.hello.step_s
        assert step_s == pytest.approx(0.01)
        obs, info = env.step(ACTION)
        assert obs["step"] == 10 and obs["t_s"] == pytest.approx(10 * step_s)
        obs, info = env.step(ACTION, steps=25)
        assert obs["step"] == 35 and info["t_s"] == pytest.approx(35 * step_s)
        # The vehicle moves under the propeller, and the true state trails one step.
        assert obs["state"]["t_s"] == pytest.approx(34 * step_s)
        for _ in range(10):
            obs, info = env.step(ACTION, steps=20)
        assert obs["state"]["nu_B"][0] > 0.1
        assert isinstance(obs["frames"]["altimeter"], bathyray.EchoSounderFrame)
        assert obs["frames"]["altimeter"].has_return
        assert not info["done"]


def test_a_bad_action_names_the_key():
    with bathyray.Env(SCENARIO) as env:
        env.reset()
        with pytest.raises(bathyray.BathyrayError, match="thruster"):
            env.step({"thruster": {"propeller": 1}})
