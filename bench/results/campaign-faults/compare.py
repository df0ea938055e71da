#!/usr/bin/env python3
"""Before/after table of the issue-22 fault sweeps: python3 compare.py > table.md (stdlib only);
`python3 compare.py default > default-set.md` for the default set.

Reads {before,after,linear}/{float,fixed16}/campaign.csv (written by `imb campaign`); one row a
scenario: the best baseline (hold-last, zero-action, no-detection), ve-bridging before and
after with the trained VE, and after with the linearised plant as the VE (the one
`imb ve choose` keeps for the cart-pole, scripts/main.sh's), and whether each after column
is >= the best baseline - 1 point (the issue's goal)."""
import csv
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
BASELINES = ("hold-last", "zero-action", "no-detection")


def load(path):
    table = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            table.setdefault(row["scenario"], {})[row["strategy"]] = 100.0 * float(row["survival"])
    return table


def default_set():
    """The default set: the committed campaign (before) against after/default-*."""
    committed = {"float": "../campaign/campaign.csv", "fixed16": "../campaign/fixed16/campaign.csv"}
    for number, path in committed.items():
        before = load(os.path.join(HERE, path))
        after_path = os.path.join(HERE, "after", "default-" + number, "campaign.csv")
        if not os.path.exists(after_path):
            continue
        after = load(after_path)
        print(f"\n### default set, {number}\n")
        print("| scenario | best baseline | ve-bridging before | ve-bridging after | after >= best baseline - 1 |")
        print("|---|---:|---:|---:|---|")
        for scenario, cells in before.items():
            best = max(cells[s] for s in BASELINES)
            new = after[scenario]["ve-bridging"]
            ok = "yes" if new >= best - 1.0 else "**no**"
            print(f"| {scenario} | {best:.0f} % | {cells['ve-bridging']:.0f} % | {new:.0f} % | {ok} |")


def main():
    if len(sys.argv) > 1 and sys.argv[1] == "default":
        default_set()
        return
    for number in ("float", "fixed16"):
        before = load(os.path.join(HERE, "before", number, "campaign.csv"))
        afters = []
        for folder in ("after", "linear"):
            path = os.path.join(HERE, folder, number, "campaign.csv")
            afters.append(load(path) if os.path.exists(path) else {})
        print(f"\n### {number}\n")
        print("| scenario | best baseline | ve-bridging before | after, trained VE | >= best - 1 "
              "| after, linear VE | >= best - 1 |")
        print("|---|---:|---:|---:|---|---:|---|")
        for scenario, cells in before.items():
            best = max(cells[s] for s in BASELINES)
            shown = []
            for after in afters:
                new = after.get(scenario, {}).get("ve-bridging")
                ok = "—" if new is None else ("yes" if new >= best - 1.0 else "**no**")
                shown.append(("—" if new is None else f"{new:.0f} %") + f" | {ok}")
            print(f"| {scenario} | {best:.0f} % | {cells['ve-bridging']:.0f} % | {' | '.join(shown)} |")


if __name__ == "__main__":
    main()
