"""Error vs cost: gas_cost_accuracy.py CSV NAMES(comma) LABEL PNG."""
import csv
import sys
from collections import defaultdict

import matplotlib.pyplot as plt

path, names, label, png = sys.argv[1], sys.argv[2].split(","), sys.argv[3], sys.argv[4]
data = defaultdict(list)
for r in csv.DictReader(open(path)):
    if float(r["complete"]) > 0:
        data[int(float(r["integrator_index"]))].append(
            (float(r["rhs_evaluations"]), float(r["wall_time_s"]), max(float(r["max_error"]), 1e-16)))
fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), sharey=True)
for k, pts in sorted(data.items()):
    style = "o-" if names[k].startswith(("cvode", "arkode")) else "s--"
    axes[0].loglog([p[0] for p in pts], [p[2] for p in pts], style, label=names[k])
    axes[1].loglog([max(p[1], 1e-6) for p in pts], [p[2] for p in pts], style, label=names[k])
axes[0].set_xlabel("right-hand-side evaluations")
axes[1].set_xlabel("wall time [s] (median of 3)")
axes[0].set_ylabel("max pressure error / supply pressure")
for ax in axes:
    ax.grid(True, which="both", lw=0.3)
axes[1].legend(fontsize=8, ncol=2)
fig.suptitle(f"Gas integrators, cost vs accuracy: {label} (rtol 1e-4 ... 1e-10)")
fig.tight_layout()
fig.savefig(png, dpi=130)
