"""Steps per integrator on the stiff chain: gas_stiff.py CSV NAMES PNG."""
import csv
import sys

import matplotlib.pyplot as plt

path, names, png = sys.argv[1], sys.argv[2].split(","), sys.argv[3]
rows = list(csv.DictReader(open(path)))
fig, ax = plt.subplots(figsize=(8, 4.2))
order = ["cvode_bdf"] + [n for n in names if n != "cvode_bdf"]
names = order
for r in rows:
    k = int(float(r["integrator_index"]))
    ok = float(r["complete"]) > 0
    ax.bar(k, float(r["steps"]), color="tab:green" if ok else "tab:red")
    ax.text(k, float(r["steps"]) * 1.15, "ok" if ok else "failed", ha="center", fontsize=7)
ax.set_yscale("log")
ax.set_xticks(range(len(names)), names, rotation=30, fontsize=8)
ax.set_ylabel("accepted steps (cap: 100 x cvode_bdf)")
ax.set_title("Stiff chain of 20 small compartments, 1 s")
ax.grid(True, axis="y", which="both", lw=0.3)
fig.tight_layout()
fig.savefig(png, dpi=130)
