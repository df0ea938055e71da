#!/usr/bin/env python3
"""Fails when one control step costs more or fewer instructions in some mode
or verdict than in another: runs a fw_cost image under QEMU -icount (the
same run as scripts/cost_report.py), takes the min and max instructions of
every (mode, verdict) pair the script reached, and fails if the overall
max − min exceeds --max-spread. A ctest of the cross builds
(targets/mps2/CMakeLists.txt holds the bound per CPU and number type).
  step_spread.py IMAGE.elf --machine mps2-an386 --cpu cortex-m4 --max-spread N"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cost_report import instructions, run_image  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("elf")
    p.add_argument("--machine", required=True)
    p.add_argument("--cpu", required=True)
    p.add_argument("--max-spread", type=int, required=True)
    a = p.parse_args()
    head, steps = run_image(a.elf, a.machine, a.cpu)
    if not steps:
        sys.exit(f"step_spread: {a.elf}: no step counts in the output")
    rows = []
    for (mode, verdict), (count, lo, hi) in sorted(steps.items()):
        rows.append((mode, verdict, count, instructions(lo, head["baseline_ticks"]),
                     instructions(hi, head["baseline_ticks"])))
    low = min(r[3] for r in rows)
    high = max(r[4] for r in rows)
    for mode, verdict, count, lo, hi in rows:
        marks = (" <- cheapest" if lo == low else "") + (" <- dearest" if hi == high else "")
        print(f"{mode}/{verdict}: {count} steps, {lo}..{hi} instructions{marks}")
    spread = high - low
    print(f"spread {spread} instructions ({low}..{high}), bound {a.max_spread}")
    if spread > a.max_spread:
        sys.exit(f"step_spread: {a.cpu}: spread {spread} exceeds the bound {a.max_spread}: "
                 "a path of the control step got cheaper or dearer than the others")


if __name__ == "__main__":
    main()
