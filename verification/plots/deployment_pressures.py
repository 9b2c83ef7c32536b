"""Chamber pressures of a deployment: deployment_pressures.py HISTORY.csv PNG.

Plots every p_gauge_<compartment> column of `inflate run`'s history.csv against time."""
import csv
import sys

import matplotlib.pyplot as plt

path, png = sys.argv[1:3]
rows = list(csv.DictReader(open(path)))
t = [float(r["time"]) for r in rows]
cols = [c for c in rows[0].keys() if c.startswith("p_gauge_")]
fig, ax = plt.subplots(figsize=(6.5, 4.2))
for c in cols:
    ax.plot(t, [float(r[c]) / 1e3 for r in rows], label=c[len("p_gauge_"):])
ax.set_xlabel("time [s]")
ax.set_ylabel("gauge pressure [kPa]")
ax.set_title("chamber pressures")
ax.grid(True, lw=0.3)
ax.legend(fontsize=7, ncol=2)
fig.tight_layout()
fig.savefig(png, dpi=130)
