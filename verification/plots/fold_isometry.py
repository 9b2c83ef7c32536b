"""Edge strain vs axial position for the folded tubes + torus strain histogram:
fold_isometry.py EDGE_CSV TORUS_CSV PNG."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

edge_csv, torus_csv, png = sys.argv[1:4]
names = ["one-fold tube (Z, 40 deg)", "4-link Z-fold tube (60 deg)", "curve-folded tube (log spiral, 8 compartments)"]
kinds = {0: ("checked", "tab:blue"), 1: ("in a fold zone", "tab:orange"), 2: ("caps / bulkheads", "tab:gray")}
data = {}
for r in csv.DictReader(open(edge_csv)):
    data.setdefault(int(float(r["tube"])), []).append((float(r["z_mid"]), float(r["strain"]), int(float(r["kind"]))))
fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
for t, ax in zip(range(3), axes.flat):
    for k, (label, color) in kinds.items():
        pts = [(z, e) for z, e, kk in data.get(t, []) if kk == k]
        if pts:
            ax.plot([p[0] * 1e3 for p in pts], [p[1] * 100 for p in pts], ".", ms=1.5, color=color, label=label)
    ax.axhline(1.0, color="k", lw=0.6, ls="--")
    ax.axhline(-1.0, color="k", lw=0.6, ls="--")
    ax.set_xlabel("reference axial position of the edge midpoint [mm]")
    ax.set_ylabel("edge strain l/L - 1 [%]")
    ax.set_title(names[t], fontsize=9)
    ax.set_ylim(-100, 100)
    ax.set_yscale("symlog", linthresh=1.0)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, markerscale=6)
tor = {}
for r in csv.DictReader(open(torus_csv)):
    tor.setdefault(int(float(r["mesh"])), []).append(float(r["strain"]) * 100)
ax = axes.flat[3]
labels = {0: "paper mesh 24 x 6", 1: "refined 96 x 16"}
for m, v in sorted(tor.items()):
    ax.hist(v, bins=60, alpha=0.6, density=True, label=labels.get(m, str(m)))
ax.set_xlabel("edge strain l/L - 1 [%]")
ax.set_ylabel("density")
ax.set_title("folded torus (not developable): initial strain", fontsize=9)
ax.legend(fontsize=7)
ax.grid(True, lw=0.3)
fig.tight_layout()
fig.savefig(png, dpi=120)
