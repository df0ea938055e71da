#!/usr/bin/env python3
"""Writes the README's headline benchmark table from bench/results/headline/*.csv
(scripts/bench.sh makes them), between the two marker lines below. Values are
copied as written in the CSVs; tests/docs/test_readme_figures.cpp checks each
row against the file and metric it names.

    scripts/bench_readme_table.py [REPO_ROOT]
"""
import csv
import os
import sys

BEGIN = "<!-- scripts/bench.sh writes this table from bench/results/headline/*.csv; do not edit by hand -->"
END = "<!-- end of the scripts/bench.sh table -->"

# (file prefix, metric, what it is). {ref} is the inference reference the
# file was measured against (rtneural, or eigen_standin without RTNeural).
ROWS = [
    ("inference", "actor.imbrt_float.median_ns", "actor 4-64-64-1, float, batch-1 latency"),
    ("inference", "actor.imbrt_float.speedup_vs_{ref}", "actor float: speed-up over {ref_name} (median of per-round ratios)"),
    ("inference", "actor.imbrt_float_every_term.median_ns", "actor float, every ReLU active (worst case)"),
    ("inference", "actor.{ref}.median_ns", "actor, {ref_name}"),
    ("inference", "actor.imbrt_fixed16.median_ns", "actor, Fixed16 (float in/out)"),
    ("inference", "ve.imbrt_float.median_ns", "VE 5-64-64-4, float, batch-1 latency"),
    ("inference", "ve.imbrt_float.speedup_vs_{ref}", "VE float: speed-up over {ref_name} (median of per-round ratios)"),
    ("inference", "ve.imbrt_float_every_term.median_ns", "VE float, every ReLU active (worst case)"),
    ("inference", "ve.{ref}.median_ns", "VE, {ref_name}"),
    ("inference", "ve.imbrt_fixed16.median_ns", "VE, Fixed16 (float in/out)"),
    ("control-step", "control_step/float.cpu_ns", "whole control step, float"),
    ("control-step", "control_step/fixed16.cpu_ns", "whole control step, Fixed16"),
    ("training", "BM_TrainStep/256/64.steps_per_s", "DDPG training steps per second (batch 256, one thread)"),
    ("embedded", "cortex-m4.float.step_instructions_per_mac", "Cortex-M4F control step, float, instructions per MAC"),
    ("embedded", "cortex-m4.fixed.step_instructions_per_mac", "Cortex-M4F control step, Fixed16, instructions per MAC"),
]
REF_NAMES = {"rtneural": "RTNeural ModelT", "eigen_standin": "the Eigen stand-in of RTNeural"}


def read(path):
    with open(path, newline="") as f:
        return {r["metric"]: r for r in csv.DictReader(f)}


def table(headline_dir):
    # The portable preset's file before host-native's.
    files = sorted((f for f in os.listdir(headline_dir) if f.endswith(".csv")), key=lambda f: ("native" in f, f))
    lines = [
        "| headline benchmark (`bench/results/headline/`) | value | unit | source: file, metric | preset | commit | CPU |",
        "|---|---:|---|---|---|---|---|",
    ]
    for prefix, metric, what in ROWS:
        for name in files:
            stem = name[: -len(".csv")]
            if stem != prefix and not stem.startswith(prefix + "-"):
                continue
            rows = read(os.path.join(headline_dir, name))
            ref = next((r for r in REF_NAMES if any(m.endswith("speedup_vs_" + r) for m in rows)), "rtneural")
            key = metric.format(ref=ref)
            if key not in rows:
                continue
            r = rows[key]
            label = what.format(ref_name=REF_NAMES[ref])
            lines.append(f"| {label} | {r['value']} | {r['unit']} | `{name}`: `{key}` | {r['preset']} | {r['commit']} | {r['cpu']} |")
    return lines


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    readme = os.path.join(root, "README.md")
    with open(readme) as f:
        text = f.read().split("\n")
    if BEGIN not in text or END not in text:
        sys.exit(f"bench_readme_table.py: error: {readme}: the marker lines are missing:\n{BEGIN}\n{END}")
    a, b = text.index(BEGIN), text.index(END)
    new = text[: a + 1] + table(os.path.join(root, "bench/results/headline")) + text[b:]
    tmp = readme + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(new))
    os.replace(tmp, readme)
    print(f"bench_readme_table.py: wrote the headline table of {readme}")


if __name__ == "__main__":
    main()
