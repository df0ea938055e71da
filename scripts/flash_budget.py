#!/usr/bin/env python3
"""Fails when a fw_cost image's flash without the weights and the measurement
harness (the runtime, fault logic, the networks' code and the blob loader)
exceeds --max bytes: the part `scripts/cost_report.py` reports as
flash_excluding_weights_and_harness, split by symbol the same way. A ctest
of the cross builds (targets/mps2/CMakeLists.txt holds the budget).
  flash_budget.py IMAGE.elf --max N"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cost_report import flash_without_weights_and_harness  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    p.add_argument("elf")
    p.add_argument("--max", type=int, required=True)
    a = p.parse_args()
    used, total = flash_without_weights_and_harness(a.elf)
    print(f"flash_budget: {os.path.basename(a.elf)}: {used} B without weights or harness "
          f"({total} B in all), budget {a.max} B")
    if used > a.max:
        sys.exit(f"flash_budget: {a.elf}: {used} B exceeds the budget of {a.max} B by {used - a.max} B")


if __name__ == "__main__":
    main()
