#!/usr/bin/env python3
"""Pools `imb hil` chunk folders (one per board and seed) into one row per
board: episodes, survived, the 95 % Wilson lower bound, the seeds whose
outcome differs from the in-process target, worst |theta| and link faults.

  scripts/hil_chunks_summary.py CHUNKS_DIR [--csv OUT.csv]

CHUNKS_DIR holds <board>-seed<S>/ folders with campaign.csv and comparison.csv
(as `imb hil --out` writes them). Prints a Markdown table; --csv also writes
the rows (whole or not at all)."""
import argparse, csv, math, os, re, sys


def wilson_low(k, n, z=1.959963984540054):
    if n == 0:
        return 0.0
    p = k / n
    centre = p + z * z / (2 * n)
    margin = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return (centre - margin) / (1 + z * z / n)


def rows_of(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("chunks")
    ap.add_argument("--csv")
    a = ap.parse_args()
    boards = {}
    for name in sorted(os.listdir(a.chunks)):
        m = re.fullmatch(r"(.+)-seed(\d+)", name)
        folder = os.path.join(a.chunks, name)
        if not m or not os.path.isfile(os.path.join(folder, "hil.md")):
            continue  # an unfinished chunk (imb hil writes hil.md last)
        b = boards.setdefault(m.group(1), {"seeds": [], "episodes": 0, "survived": 0, "differing": 0,
                                            "worst_abs_theta": 0.0, "link_faults": 0})
        b["seeds"].append(int(m.group(2)))
        for r in rows_of(os.path.join(folder, "campaign.csv")):
            b["episodes"] += int(r["episodes"])
            b["survived"] += int(r["survived"])
            b["worst_abs_theta"] = max(b["worst_abs_theta"], float(r["worst_abs_theta"]))
            b["link_faults"] += int(r["faults_injected"])
        for r in rows_of(os.path.join(folder, "comparison.csv")):
            b["differing"] += int(r["seeds_differing"])
    if not boards:
        sys.exit(f"{a.chunks}: no finished chunk folders (<board>-seed<S>/ with hil.md)")
    header = ["board", "seeds", "episodes", "survived", "wilson_low_95", "seeds_differing_from_inprocess",
              "worst_abs_theta", "link_faults_both_ways"]
    out = []
    for board, b in sorted(boards.items()):
        s = sorted(b["seeds"])
        out.append([board, f"{s[0]}-{s[-1]} ({len(s)})", b["episodes"], b["survived"],
                    f"{wilson_low(b['survived'], b['episodes']):.4f}", b["differing"],
                    f"{b['worst_abs_theta']:.4f}", b["link_faults"]])
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for r in out:
        print("| " + " | ".join(str(c) for c in r) + " |")
    if a.csv:
        tmp = a.csv + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(header)
            w.writerows(out)
        os.replace(tmp, a.csv)


if __name__ == "__main__":
    main()
