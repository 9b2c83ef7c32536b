"""One-fold tube (paper Fig 12-13): one_fold_tube.py CSV WHAT PNG, WHAT = pressures | angle | tip.

CSV columns: variant, time, p_gauge_c0, p_gauge_c1, fold_angle_deg, tip_speed, tip_acceleration
(variant 0 = (a) moment-driven spring-mass, 1 = (a) moment-driven FE, 2 = (b) pressure-driven
spring-mass, 3 = (c) pressure-driven FE reference)."""
import csv
import sys

import matplotlib.pyplot as plt

path, what, png = sys.argv[1:4]
names = {0: "(a) moment-driven spring-mass", 1: "(a) moment-driven FE (deal.II)",
         2: "(b) pressure-driven spring-mass", 3: "(c) pressure-driven FE (deal.II)"}
data = {}
for r in csv.DictReader(open(path)):
    data.setdefault(int(float(r["variant"])), []).append(r)
fig, ax = plt.subplots(figsize=(6.8, 4.3))
for k, rows in sorted(data.items()):
    t = [float(r["time"]) for r in rows]
    col = ["C0", "C3", "C1", "C2"][k % 4]
    if what == "pressures":
        ax.plot(t, [float(r["p_gauge_c0"]) / 1e3 for r in rows], "-", color=col, label=names[k] + ", chamber 1")
        ax.plot(t, [float(r["p_gauge_c1"]) / 1e3 for r in rows], "--", color=col, label=names[k] + ", chamber 2")
    elif what == "angle":
        ax.plot(t, [float(r["fold_angle_deg"]) for r in rows], "-", color=col, label=names[k])
    else:
        ax.plot(t, [float(r["tip_speed"]) for r in rows], "-", color=col, label=names[k] + ", speed [m/s]")
        ax2 = ax.twinx() if k == 0 else ax2
        ax2.plot(t, [float(r["tip_acceleration"]) for r in rows], ":", color=col, label=names[k] + ", acceleration")
        ax2.set_ylabel("tip acceleration [m/s²]")
if what == "pressures":
    ax.axhline(35, color="k", lw=0.6, ls=":")
    ax.axvline(0.9, color="k", lw=0.6, ls=":")
    ax.set_ylabel("gauge pressure [kPa]")
    ax.set_title("Fig 12: chamber pressures (paper: opening 0.9 s, 35 kPa)")
elif what == "angle":
    for y in (40, 180):
        ax.axhline(y, color="k", lw=0.6, ls=":")
    ax.axvline(0.9, color="k", lw=0.6, ls=":")
    ax.set_ylabel("included fold angle [deg]")
    ax.set_title("Fig 13: fold angle (paper: 40 deg until ~0.9 s, then 180 deg)")
else:
    ax.set_ylabel("tip speed [m/s]")
    ax.set_title("tip of the tube (end-rim centroid)")
ax.set_xlabel("time [s]")
ax.grid(True, lw=0.3)
ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(png, dpi=130)
