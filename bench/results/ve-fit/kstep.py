#!/usr/bin/env python3
"""k-step held-out errors of three models on the same calibration rows of the
actor's log: the fitted VE and the in-loop VE (both from fit.txt, i.e. `imb ve
fit --compare`, through core) and the linearised plant the LQR fallback is
computed from (x' = A x + B a at the upright state, central differences of the
plant's step as sim/lqr.hpp; here bench/pytorch/ddpg_torch.py's CartPole,
the same dynamics in numpy). The calibration split is the one `imb ve fit`
uses (tools/train/ve_fit_data.cpp: 200-row blocks, held out with share 0.2
by the trainer's splitmix64 hash, halved by the same hash at block + 2^40).
Usage: /usr/bin/python3 bench/results/ve-fit/kstep.py LOG.csv bench/results/ve-fit
Writes kstep.csv and prints it as a markdown table."""
import csv
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "pytorch"))
from ddpg_torch import CartPole  # noqa: E402

M64 = (1 << 64) - 1
CHANNELS = ["x", "x_dot", "theta", "theta_dot"]
HORIZONS = [1, 10, 25, 50]


def held_out(index, share):
    x = (index + 0x9E3779B97F4A7C15) & M64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & M64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & M64
    x ^= x >> 31
    return (x >> 11) * 2.0 ** -53 < share


def calibration(block, share=0.2):
    return held_out(block, share) and held_out(block + (1 << 40), 0.5)


def linear_model():
    import random
    env = CartPole(random.Random(0))

    def step(s, a):
        env.s, env.t = list(s), 0
        return np.array(env.step(a)[0])

    h = 1e-6
    a_mat = np.stack([(step(h * e, 0.0) - step(-h * e, 0.0)) / (2 * h) for e in np.eye(4)], 1)
    b = (step(np.zeros(4), h) - step(np.zeros(4), -h)) / (2 * h)
    return a_mat, b


def fit_tables(fit_txt):
    """{'fitted': {(channel, k): rms}, 'in-loop': ...} from the first ve fit of fit.txt."""
    out, name, header = {}, None, None
    for line in open(fit_txt):
        if line.startswith("held-out (calibration) error of the fitted VE"):
            name = "fitted" if "fitted" not in out else None
        elif line.endswith("'s VE on the same rows:\n"):
            name = "in-loop" if "in-loop" not in out else None
        elif name and line.startswith("channel"):
            header = line.split()
            out[name] = {}
        elif name and line.split() and line.split()[0] in CHANNELS:
            cells = line.split()
            for k in HORIZONS:
                col = 4 + (header.index(f"k={k}") - 7) // 2  # header words: channel, 3 x two, then k=N RMS pairs
                out[name][(cells[0], k)] = float(cells[col])
        elif name and line.startswith("k-step windows"):
            name = None
    return out


def main():
    log, out = sys.argv[1], Path(sys.argv[2])
    rows, prev_next = [], None
    for i, r in enumerate(csv.reader(open(log))):
        if i == 0:
            continue
        state, nxt = r[0:4], r[5:9]
        rows.append({"s": np.array(list(map(float, state))), "a": float(r[4]), "next": np.array(list(map(float, nxt))),
                     "cont": prev_next == state, "cal": calibration((len(rows)) // 200)})
        prev_next = nxt
    a_mat, b = linear_model()
    errors = {}
    for k in HORIZONS:
        e = []
        for j in range(len(rows) - k + 1):
            if not all(rows[j + i]["cal"] and (i == 0 or rows[j + i]["cont"]) for i in range(k)):
                continue
            s = rows[j]["s"].copy()
            for i in range(k):
                s = a_mat @ s + b * rows[j + i]["a"]
            e.append(s - rows[j + k - 1]["next"])
        e = np.array(e)
        for c, name in enumerate(CHANNELS):
            errors[(name, k)] = math.sqrt(float(np.mean(e[:, c] ** 2)))
    tables = fit_tables(out / "fit.txt")
    tables["linearised plant (LQR's model)"] = errors
    with open(out / "kstep.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["model", "channel"] + [f"k{k}_rms" for k in HORIZONS])
        for model, t in tables.items():
            for c in CHANNELS:
                w.writerow([model, c] + [f"{t[(c, k)]:.6g}" for k in HORIZONS])
    print("| model | channel | " + " | ".join(f"k={k} RMS" for k in HORIZONS) + " |")
    print("|---|---|" + "---:|" * len(HORIZONS))
    for model, t in tables.items():
        for c in CHANNELS:
            print(f"| {model} | {c} | " + " | ".join(f"{t[(c, k)]:.3g}" for k in HORIZONS) + " |")


main()
