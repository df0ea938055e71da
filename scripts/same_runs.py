#!/usr/bin/env python3
"""Are two sets of run folders the same training, episode for episode?

  python3 scripts/same_runs.py RERUN_DIR COMMITTED_DIR

For every run folder in RERUN_DIR (a summary.json one level down) that
COMMITTED_DIR also holds, compares episodes.csv without its wall_s column and
summary.json without the fields that depend on the machine or the build
(wall_s, cpu_s, steps_per_s, commit, config_file), on the keys both files
have (older builds wrote fewer). Prints one line per run and a total; exits 1
if any run differs or has no counterpart.
"""
import csv
import json
import pathlib
import sys

MACHINE_FIELDS = {"wall_s", "cpu_s", "steps_per_s", "commit", "config_file"}


def episodes_without_time(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    drop = rows[0].index("wall_s")
    return [r[:drop] + r[drop + 1:] for r in rows]


def summary_without_machine(path):
    with open(path) as f:
        return {k: v for k, v in json.load(f).items() if k not in MACHINE_FIELDS}


def same_on_common_keys(a, b):
    if isinstance(a, dict) and isinstance(b, dict):
        return all(same_on_common_keys(a[k], b[k]) for k in a.keys() & b.keys())
    return a == b


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    rerun, committed = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    same = differ = missing = 0
    for summary in sorted(rerun.glob("*/summary.json")):
        run = summary.parent.name
        other = committed / run
        if not (other / "summary.json").is_file():
            print(f"{run}: no committed counterpart")
            missing += 1
            continue
        diffs = []
        if episodes_without_time(summary.parent / "episodes.csv") != episodes_without_time(other / "episodes.csv"):
            diffs.append("episodes.csv")
        if not same_on_common_keys(summary_without_machine(summary), summary_without_machine(other / "summary.json")):
            diffs.append("summary.json")
        print(f"{run}: {'same' if not diffs else 'DIFFERS in ' + ', '.join(diffs)}")
        same += not diffs
        differ += bool(diffs)
    print(f"{same} same, {differ} different, {missing} without a counterpart")
    return 0 if differ == 0 and missing == 0 and same > 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
