#!/usr/bin/env python3
"""A lawnmower survey flown from Python with bathyray.Env and the autopilot.

    PYTHONPATH=build/python python3 python/examples/lawnmower_env.py

The REMUS 100 of tests/python/data/env_remus.yaml holds 5 m depth at 1.5 m/s and turns
between legs of 40 m, heading north then south; every second the loop reads the true
state and the altimeter and prints them.
"""

import math
import os

import bathyray

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCENARIO = os.path.join(ROOT, "tests", "python", "data", "env_remus.yaml")


def main():
    with bathyray.Env(SCENARIO, steps_per_action=100) as env:  # 100 x 0.01 s = 1 s
        obs = env.reset(seed=1)
        leg_start_north, heading = 30.0, 0.0
        while True:
            action = {"autopilot": {"depth_m": 5.0, "heading_rad": heading, "speed_mps": 1.5}}
            obs, info = env.step(action)
            if info["done"]:
                break
            state = obs["state"]
            north = state["position_ned_m"][0]
            if abs(north - leg_start_north) > 40.0:  # end of the leg: turn round
                heading = math.pi - heading
                leg_start_north = north
            altimeter = obs["frames"].get("altimeter")
            altitude = f"{altimeter.range_m:.2f} m" if altimeter and altimeter.has_return else "-"
            print(f"t {obs['t_s']:6.2f} s  N {north:7.2f}  E {state['position_ned_m'][1]:7.2f}  "
                  f"depth {state['position_ned_m'][2]:5.2f} m  altitude {altitude}")


if __name__ == "__main__":
    main()
