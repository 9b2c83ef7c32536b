"""Wall stresses of the capped cylinder: cylinder_stress.py CSV LENGTH PNG."""
import csv
import sys

import matplotlib.pyplot as plt

path, length, png = sys.argv[1], float(sys.argv[2]), sys.argv[3]
rows = list(csv.DictReader(open(path)))
z = [float(r["z"]) / length for r in rows]
fig, ax = plt.subplots(figsize=(6.5, 4.5))
ax.plot(z, [float(r["hoop_over_exact"]) for r in rows], ".", ms=2, label=r"$\sigma_\theta / (pr/t)$")
ax.plot(z, [float(r["axial_over_exact"]) for r in rows], ".", ms=2, label=r"$\sigma_x / (pr/2t)$")
ax.axvspan(0.25, 0.75, color="0.9", label="compared region")
ax.axhline(1.01, color="k", lw=0.5, ls="--")
ax.axhline(0.99, color="k", lw=0.5, ls="--", label="±1 %")
ax.set_ylim(0.9, 1.1)
ax.set_xlabel("z / L (element centroids)")
ax.set_ylabel("stress / thin-wall value")
ax.set_title("Capped cylinder under internal pressure")
ax.legend(loc="lower center", fontsize=8)
ax.grid(True, lw=0.3)
fig.tight_layout()
fig.savefig(png, dpi=130)
