#!/usr/bin/env python3
"""ve-swap.png and ve-swap.csv from the four campaign folders here: survival of a
single blackout from rest (bridge-only: the VE alone) against its length."""
import csv, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
# (folder, label, colour = whose VE, marker = whose actor)
OLD, NEW = "tab:blue", "tab:orange"
blobs = [("old", "old actor + old VE (imb-gated s10)", OLD, "o"),
         ("new-actor-old-ve", "new actor + old VE", OLD, "x"),
         ("new", "new actor + new VE (imb-gated-early + θ reward s10)", NEW, "x"),
         ("old-actor-new-ve", "old actor + new VE", NEW, "o")]
rows = []
fig, ax = plt.subplots(figsize=(7, 4))
for name, label, colour, marker in blobs:
    with open(os.path.join(here, name, "sweep.csv")) as f:
        pts = [(int(r["blackout_steps"]), 100 * float(r["survival"])) for r in csv.DictReader(f)
               if r["variant"] == "bridge-only"]
    rows += [(name, n, s) for n, s in pts]
    ax.plot([p[0] for p in pts], [p[1] for p in pts], color=colour, marker=marker, markersize=8,
            linestyle="-" if marker == "o" else ":", label=label)
ax.set_xlabel("single blackout from rest (steps of 20 ms)")
ax.set_ylabel("survival, VE alone (%)")
ax.set_title("Bridging follows the VE (colour), not the actor (marker); 100 episodes a point")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
tmp = os.path.join(here, ".ve-swap.png.tmp")
fig.savefig(tmp, dpi=110, bbox_inches="tight", format="png")
os.replace(tmp, os.path.join(here, "ve-swap.png"))
tmp = os.path.join(here, ".ve-swap.csv.tmp")
with open(tmp, "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(["blob", "blackout_steps", "bridge_only_survival_percent"])
    w.writerows(rows)
os.replace(tmp, os.path.join(here, "ve-swap.csv"))
