"""Pressure histories of `inflate gas`: gas_pressures.py GAS_CSV SUMMARY_JSON PNG."""
import csv
import json
import sys

import matplotlib.pyplot as plt

path, summary_path, png = sys.argv[1:4]
rows = list(csv.DictReader(open(path)))
summary = json.load(open(summary_path))
pa = summary.get("ambient_pressure", 0.0)
names = summary["compartments"]
t = [float(r["time"]) for r in rows]
fig, ax = plt.subplots(figsize=(7, 4.5))
for n in names:
    ax.plot(t, [(float(r[f"P_{n}"]) - pa) / 1e3 for r in rows], label=n)
for e in summary.get("events", []):
    ax.axvline(e["time"], color="0.6", lw=0.7, ls="--")
    ax.text(e["time"], ax.get_ylim()[1] * 0.95, " " + e["name"], fontsize=7, rotation=90, va="top")
ax.set_xlabel("time [s]")
ax.set_ylabel("gauge pressure P - P_a [kPa]")
ax.set_title(f"{summary['name']} ({summary['integrator']})")
ax.grid(True, lw=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(png, dpi=130)
