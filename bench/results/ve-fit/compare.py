#!/usr/bin/env python3
"""Tables of bench/results/ve-fit/: campaign survival per scenario and the
blackout sweep for each blob, from the campaign-*.csv / sweep-*.csv files
run.sh copies here. Writes comparison.csv and sweep-comparison.csv, and
prints both as markdown for the README of this folder."""
import csv
import sys
from pathlib import Path

out = Path(sys.argv[1] if len(sys.argv) > 1 else "bench/results/ve-fit")
names = [n for n in ("in-loop", "fitted", "fitted-default-residual", "fitted-lqr-log", "old-fit-lqr-log",
                     "old-fit-actor-log") if (out / f"campaign-{n}.csv").exists()]

def survival(name):
    return {r["scenario"]: float(r["survival"]) for r in csv.DictReader(open(out / f"campaign-{name}.csv"))
            if r["strategy"] == "ve-bridging"}

def bridge_only(name):
    return {int(r["blackout_steps"]): float(r["survival"]) for r in csv.DictReader(open(out / f"sweep-{name}.csv"))
            if r["variant"] == "bridge-only"}

def longest(sweep):
    best = 0
    for length in sorted(sweep):
        if sweep[length] < 0.95:
            break
        best = length
    return best

surv = {n: survival(n) for n in names}
sweep = {n: bridge_only(n) for n in names}
with open(out / "comparison.csv", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["scenario"] + names)
    for sc in surv["in-loop"]:
        w.writerow([sc] + [f"{surv[n][sc]:.4f}" for n in names])
with open(out / "sweep-comparison.csv", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["blackout_steps"] + names)
    for length in sorted(sweep["in-loop"]):
        w.writerow([length] + [f"{sweep[n][length]:.4f}" for n in names])

print("| scenario (ve-bridging survival) | " + " | ".join(names) + " |")
print("|---|" + "---:|" * len(names))
for sc in surv["in-loop"]:
    ref = surv["in-loop"][sc]
    cells = []
    for n in names:
        v = surv[n][sc]
        cells.append(f"**{100 * v:.0f} %**" if abs(v - ref) > 0.02 + 1e-9 else f"{100 * v:.0f} %")
    print(f"| {sc} | " + " | ".join(cells) + " |")
within = {n: sum(abs(surv[n][s] - surv["in-loop"][s]) <= 0.02 + 1e-9 for s in surv["in-loop"]) for n in names}
print("| scenarios within 2 points of in-loop | " + " | ".join(f"{within[n]}/{len(surv['in-loop'])}" for n in names) + " |")
print()
print("| blackout steps (bridge-only survival) | " + " | ".join(names) + " |")
print("|---|" + "---:|" * len(names))
for length in sorted(sweep["in-loop"]):
    print(f"| {length} | " + " | ".join(f"{100 * sweep[n][length]:.0f} %" for n in names) + " |")
print("| longest bridged (>= 95 %, every shorter too) | " + " | ".join(f"{longest(sweep[n])} steps" for n in names) + " |")
