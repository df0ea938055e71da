#!/usr/bin/env python3
"""Tables of bench/results/ve-linear from its campaign CSVs: survival per
blackout length (sweep-*.csv) and per default-set scenario (campaign-*.csv),
trained VE vs linear VE, float and Fixed16; writes tables.md, survival.csv,
scenarios.csv and survival.dat (for survival.gp)."""
import csv
import sys
from pathlib import Path

out = Path(sys.argv[1] if len(sys.argv) > 1 else "bench/results/ve-linear")
BLOBS = ["trained-float", "linear-float", "trained-fixed16", "linear-fixed16"]
BASELINES = ["hold-last", "zero-action", "no-detection"]


def read(name):
    with open(out / name) as f:
        return list(csv.DictReader(f))


def pct(v):
    return f"{100 * float(v):.0f} %"


sweep = {b: {(r["blackout_steps"], r["variant"]): r["survival"] for r in read(f"sweep-{b}.csv")} for b in BLOBS}
lengths = sorted({int(k[0]) for k in sweep[BLOBS[0]]})
camp = {b: {(r["scenario"], r["strategy"]): r["survival"] for r in read(f"campaign-{b}.csv")} for b in BLOBS}
scenarios = []
for r in read(f"campaign-{BLOBS[0]}.csv"):
    if r["scenario"] not in scenarios:
        scenarios.append(r["scenario"])

lines = []
with open(out / "survival.csv", "w", newline="") as f, open(out / "survival.dat", "w") as dat:
    w = csv.writer(f)
    cols = [(b, v) for b in BLOBS for v in ("ve-bridging", "bridge-only")] + [
        (b, "hold-last") for b in ("trained-float", "trained-fixed16")]
    w.writerow(["blackout_steps"] + [f"{b}:{v}" for b, v in cols])
    dat.write("# steps " + " ".join(f"{b}:{v}" for b, v in cols) + "\n")
    for n in lengths:
        row = [sweep[b][(str(n), v)] for b, v in cols]
        w.writerow([n] + row)
        dat.write(f"{n} " + " ".join(row) + "\n")
    lines.append("| single blackout from rest, steps | " + " | ".join(str(n) for n in lengths) + " |")
    lines.append("|---|" + "---:|" * len(lengths))
    for b, v in cols:
        lines.append(f"| {b}, {v} | " + " | ".join(pct(sweep[b][(str(n), v)]) for n in lengths) + " |")

lines.append("")
lines.append("| scenario | trained float | linear float | best baseline float | trained Fixed16 | linear Fixed16 | best baseline Fixed16 |")
lines.append("|---|---:|---:|---:|---:|---:|---:|")
short = {"float": [], "fixed16": []}
with open(out / "scenarios.csv", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["scenario", "number_type", "trained_ve_bridging", "linear_ve_bridging", "best_baseline",
                "best_baseline_strategy"])
    for s in scenarios:
        cells = []
        for t in ("float", "fixed16"):
            tr, li = camp[f"trained-{t}"][(s, "ve-bridging")], camp[f"linear-{t}"][(s, "ve-bridging")]
            best = max(BASELINES, key=lambda st: float(camp[f"trained-{t}"][(s, st)]))
            bv = camp[f"trained-{t}"][(s, best)]
            w.writerow([s, t, tr, li, bv, best])
            mark = "**" if float(li) < float(bv) - 0.01 + 1e-9 else ""
            if mark:
                short[t].append(s)
            cells += [pct(tr), f"{mark}{pct(li)}{mark}", f"{pct(bv)} ({best})"]
        lines.append(f"| {s} | " + " | ".join(cells) + " |")
lines.append("")
for t in short:
    lines.append(f"- {t}: linear VE below the best baseline − 1 point in: {', '.join(short[t]) or 'none'}")
(out / "tables.md").write_text("\n".join(lines) + "\n")
print("\n".join(lines))
