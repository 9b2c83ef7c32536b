"""Contact scenes: contact_no_intersection.py STATES_CSV PNG.

Per scene: intersecting pairs at each written state (exact test) and the smallest distance between
non-adjacent triangles over h* (search radius 2 h*: states with nothing that close are not drawn)."""
import csv
import math
import sys

import matplotlib.pyplot as plt

rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(sys.argv[1]))]
png = sys.argv[2]
names = ["sheet drop", "thrown sheets", "folded strip"]
fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
for k, ax in enumerate(axes):
    rs = [r for r in rows if int(r["scene"]) == k]
    t = [r["time"] * 1e3 for r in rs]
    d = [r["min_distance_over_h"] for r in rs]
    ax.plot([a for a, b in zip(t, d) if math.isfinite(b)], [b for b in d if math.isfinite(b)], "o-", ms=2.5,
            label="min non-adjacent distance / h*")
    ax.plot(t, [r["intersections"] for r in rs], "rx", ms=4, label="intersecting pairs")
    ax.axhline(1.0, color="k", lw=0.6)
    n = sum(int(r["intersections"]) for r in rs)
    ax.set_title(f"{names[k]}: intersections {n} in {len(rs)} states", fontsize=8)
    ax.set_xlabel("time [ms]")
    ax.grid(True, lw=0.3)
axes[0].legend(fontsize=7)
fig.tight_layout()
fig.savefig(png, dpi=130)
