"""Smallest non-adjacent triangle distance / h* per folded mesh: fold_no_intersection.py CSV NAMES PNG."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

path, names, png = sys.argv[1:4]
names = names.split(",")
rows = list(csv.DictReader(open(path)))
ratio = [float(r["min_distance"]) / float(r["contact_thickness"]) for r in rows]
pairs = [int(float(r["intersecting_pairs"])) for r in rows]
found = [float(r["distance_found"]) > 0 for r in rows]
fig, ax = plt.subplots(figsize=(8, 4.5))
colors = ["tab:red" if p > 0 else ("tab:green" if q >= 1 else "tab:orange") for p, q in zip(pairs, ratio)]
bars = ax.bar(range(len(rows)), ratio, color=colors)
for i, (b, p, f) in enumerate(zip(bars, pairs, found)):
    label = f"{p} pairs" if p > 0 else ("" if f else "> ") + f"{ratio[i]:.3g}"
    ax.text(b.get_x() + b.get_width() / 2, b.get_height() * 1.08, label, ha="center", fontsize=7)
ax.axhline(1.0, color="k", lw=0.8, ls="--", label="h* (contact thickness)")
ax.set_yscale("log")
ax.set_xticks(range(len(rows)))
ax.set_xticklabels([n.replace("_", "\n") for n in names[: len(rows)]], fontsize=7)
ax.set_ylabel("min non-adjacent triangle distance / h*")
ax.set_title(f"Folded meshes: intersecting pairs {sum(pairs)} in {len(rows)} meshes (exact test)")
ax.legend(fontsize=8)
ax.grid(True, axis="y", which="both", lw=0.3)
fig.tight_layout()
fig.savefig(png, dpi=130)
