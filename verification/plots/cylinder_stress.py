"""Wall stresses of the capped cylinder: cylinder_stress.py CSV_LEFT CSV_RIGHT LENGTH [TITLE_LEFT TITLE_RIGHT] PNG
(default titles: structured / unstructured wall)."""
import csv
import sys

import matplotlib.pyplot as plt

paths, length, png = sys.argv[1:3], float(sys.argv[3]), sys.argv[-1]
titles = sys.argv[4:6] if len(sys.argv) == 7 else ["structured (transfinite) wall", "unstructured (Frontal-Delaunay) wall"]
fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
for ax, path, title in zip(axes, paths, titles):
    rows = list(csv.DictReader(open(path)))
    z = [float(r["z"]) / length for r in rows]
    ax.plot(z, [float(r["hoop_over_exact"]) for r in rows], ".", ms=2, label=r"$\sigma_\theta / (pr/t)$")
    ax.plot(z, [float(r["axial_over_exact"]) for r in rows], ".", ms=2, label=r"$\sigma_x / (pr/2t)$")
    ax.axvspan(0.25, 0.75, color="0.92", label="compared region")
    ax.axhline(1.01, color="k", lw=0.5, ls="--")
    ax.axhline(0.99, color="k", lw=0.5, ls="--", label="±1 %")
    ax.set_ylim(0.9, 1.1)
    ax.set_xlabel("z / L (element centroids)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, lw=0.3)
axes[0].set_ylabel("element stress / thin-wall value")
axes[0].legend(loc="lower center", fontsize=8)
fig.suptitle("Capped cylinder under internal pressure (spring-mass, Green CST springs)")
fig.tight_layout()
fig.savefig(png, dpi=130)
