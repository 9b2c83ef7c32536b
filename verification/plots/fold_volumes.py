"""Volume error vs mean edge length, three bodies: fold_volumes.py CSV PNG."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

path, png = sys.argv[1:3]
names = {0: "capped tube (pi r^2 L)", 1: "torus (2 pi^2 R r^2)", 2: "reflector lens (exact lens volume)"}
series = {}
for r in csv.DictReader(open(path)):
    series.setdefault(int(float(r["body"])), []).append((float(r["mean_edge"]), float(r["relative_error"])))
fig, ax = plt.subplots(figsize=(6.5, 4.8))
for b, pts in sorted(series.items()):
    h = [p[0] for p in pts]
    e = [p[1] for p in pts]
    line, = ax.loglog(h, e, "o-", label=names.get(b, str(b)))
    ax.loglog(h, [e[-1] * (x / h[-1]) ** 2 for x in h], ":", color=line.get_color(), lw=0.8)
ax.set_xlabel("mean edge length h [m]")
ax.set_ylabel("|V_h / V - 1|")
ax.set_title("Reference compartment volumes (dotted: slope 2)")
ax.grid(True, which="both", lw=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(png, dpi=130)
