"""Error vs fixed step per nominal order: gas_orders.py CSV PNG."""
import csv
import sys
from collections import defaultdict

import matplotlib.pyplot as plt

path, png = sys.argv[1:3]
names = {2: "rk2", 4: "rk4 / arkode_erk", 5: "rkf45 / rkck", 8: "rk8pd"}
series = defaultdict(list)
for i, r in enumerate(csv.DictReader(open(path))):
    series[(float(r["nominal_order"]), i // 4)].append((float(r["step"]), float(r["relative_error"])))
fig, ax = plt.subplots(figsize=(6.5, 4.5))
labels = ["rk2", "rk4", "rkf45", "rkck", "rk8pd", "arkode_erk"]
for (order, k), pts in sorted(series.items(), key=lambda x: x[0][1]):
    h = [p[0] for p in pts]
    e = [p[1] for p in pts]
    line, = ax.loglog(h, e, "o-", label=f"{labels[k]} (nominal {int(order)})")
    ax.loglog(h, [e[-1] * (x / h[-1]) ** order for x in h], ":", color=line.get_color(), lw=0.8)
ax.set_xlabel("fixed step h [s]")
ax.set_ylabel("relative pressure error at t = 1 s")
ax.set_title("Fixed-step convergence on the blow-down closed form")
ax.grid(True, which="both", lw=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(png, dpi=130)
