#!/usr/bin/env python3
"""Writes tests/data/pendulum_gymnasium_trace.csv: Gymnasium's own Pendulum-v1
step (PendulumEnv.step and reset, run unchanged) over several episodes, for
tests/sim/pendulum_test.cpp to replay through sim/pendulum.hpp.

Gymnasium itself is not a dependency of this repository and its code is not
committed: pass the path of its pendulum.py (a checkout of
https://github.com/Farama-Foundation/Gymnasium,
gymnasium/envs/classic_control/pendulum.py). The file imports gymnasium only
for the Env base class, the Box space, a number check and rendering; this
script supplies minimal stand-ins for those, so the physics that runs is the
file's own. Needs numpy (Debian: python3-numpy).

    /usr/bin/python3 scripts/make_pendulum_trace.py PENDULUM_PY tests/data/pendulum_gymnasium_trace.csv

Actions are float64 arrays (Gymnasium's action space is float32; a float64
action keeps every operation of step() in double, as sim/pendulum.hpp is).
They include torques beyond ±2 N·m, which step() clips.
"""
import importlib.util
import sys
import types

import numpy as np


def install_gymnasium_stand_ins():
    gym = types.ModuleType("gymnasium")

    class Env:
        def reset(self, *, seed=None, options=None):
            if seed is not None:
                self.np_random = np.random.default_rng(seed)

    gym.Env = Env
    spaces = types.ModuleType("gymnasium.spaces")
    spaces.Box = lambda **kwargs: None
    gym.spaces = spaces
    envs = types.ModuleType("gymnasium.envs")
    classic = types.ModuleType("gymnasium.envs.classic_control")
    utils = types.ModuleType("gymnasium.envs.classic_control.utils")
    utils.verify_number_and_cast = float
    classic.utils = utils
    error = types.ModuleType("gymnasium.error")
    error.DependencyNotInstalled = ImportError
    for name, module in {"gymnasium": gym, "gymnasium.spaces": spaces, "gymnasium.envs": envs,
                         "gymnasium.envs.classic_control": classic,
                         "gymnasium.envs.classic_control.utils": utils, "gymnasium.error": error}.items():
        sys.modules[name] = module


def load_pendulum(path):
    install_gymnasium_stand_ins()
    spec = importlib.util.spec_from_file_location("gymnasium_pendulum", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.PendulumEnv


def action_for(policy, rng, state):
    """The torque requested this step (N·m, before Gymnasium's clip)."""
    if policy == "uniform":        # mostly in range, some beyond ±2
        return rng.uniform(-3.0, 3.0)
    if policy == "wide":           # far beyond the range, both signs
        return rng.uniform(-50.0, 50.0)
    if policy == "pump":           # bang-bang with θ̇: spins up to the ±8 rad/s clip
        return 2.5 if state[1] >= 0 else -2.5
    raise ValueError(policy)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    pendulum_env = load_pendulum(sys.argv[1])
    episodes = [  # (reset seed, reset options, action policy)
        (1, None, "uniform"), (2, None, "uniform"), (3, None, "wide"), (4, None, "pump"),
        (5, None, "uniform"), (6, {"x_init": np.pi, "y_init": 8.0}, "pump"), (7, None, "wide"),
        (8, None, "uniform"), (9, {"x_init": 0.1, "y_init": 0.1}, "uniform"), (10, None, "pump"),
        (11, None, "wide"), (12, None, "uniform"), (13, {"x_init": np.pi, "y_init": 8.0}, "wide"),
        (14, None, "uniform"), (15, None, "pump"),
    ]
    steps_per_episode = 200  # Pendulum-v1's TimeLimit
    env = pendulum_env()
    action_rng = np.random.default_rng(2024)
    rows = ["episode,step,theta,theta_dot,torque,reward,theta_next,theta_dot_next"]
    for index, (seed, options, policy) in enumerate(episodes, start=1):
        env.reset(seed=seed, options=options)
        for step in range(steps_per_episode):
            before = env.state.copy()
            torque = float(action_for(policy, action_rng, before))
            _, reward, terminated, truncated, _ = env.step(np.array([torque], dtype=np.float64))
            assert not terminated and not truncated
            after = env.state
            # repr(float): the shortest text that reads back to the same double.
            rows.append(",".join([str(index), str(step)] + [repr(float(v)) for v in
                                 (before[0], before[1], torque, reward, after[0], after[1])]))
    with open(sys.argv[2], "w") as out:
        out.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
