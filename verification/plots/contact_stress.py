"""contact_stress.py PENALTY_STEPS PENALTY_HISTORY FILTER_STEPS FILTER_HISTORY PNG.

Per variant (penalty contact; with the velocity filter): left, per 200 steps, the smallest gap of
the contact terms / h* and the largest node step / h* (over every step), with the intersecting
pairs found by the exact test on every step; right, the fold angle over the run."""
import csv
import sys

import matplotlib.pyplot as plt


def read(path):
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(path))]


fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
for (steps, hist, label, color) in ((sys.argv[1], sys.argv[2], "penalty", "C0"), (sys.argv[3], sys.argv[4], "filter 0.1 h*", "C1")):
    rows, h = read(steps), read(hist)
    t = [r["time"] for r in rows]
    a.plot(t, [r["min_gap_over_h"] for r in rows], "-", color=color, lw=0.8,
           label=f"{label}: min gap / h* ({int(rows[-1]['intersecting_pairs_so_far'])} intersections)")
    a.plot(t, [r["max_node_step_over_h"] for r in rows], ":", color=color, lw=0.8, label=f"{label}: max node step / h*")
    bad = [r for r in rows if r["intersecting_pairs"] > 0]
    if bad:
        a.plot([r["time"] for r in bad], [r["intersecting_pairs"] for r in bad], "x", color="r", ms=3)
    b.plot([r["time"] for r in h], [r["fold_angle_deg_0"] for r in h], "-", color=color, label=label)
a.axhline(0.1, color="k", lw=0.6, ls="--")
a.set_yscale("log")
a.set_xlabel("time [s]")
a.set_title("exact intersection test at every step", fontsize=9)
a.legend(fontsize=6)
a.grid(True, lw=0.3)
b.set_xlabel("time [s]")
b.set_ylabel("fold angle [deg]")
b.legend(fontsize=7)
b.grid(True, lw=0.3)
fig.tight_layout()
fig.savefig(sys.argv[5], dpi=130)
