"""Contact stability map: contact_stability_map.py MAP_CSV M_MIN PNG.

One panel per damping ratio: k_p [N/m] against dt [s] (log-log), each point stable and
penetration-free (green), unstable (red x) or penetrating (orange triangle); the bound
k_p = 0.25 m_min/dt^2 (contact::stable_stiffness), half of it, and the single-spring limit 4 m_min/dt^2."""
import csv
import sys

import matplotlib.pyplot as plt
import numpy as np

rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(sys.argv[1]))]
m_min, png = float(sys.argv[2]), sys.argv[3]
zetas = sorted({r["zeta"] for r in rows})
fig, axes = plt.subplots(1, len(zetas), figsize=(4.2 * len(zetas), 4), sharey=True)
dts = np.array(sorted({r["dt"] for r in rows}))
line = np.geomspace(dts.min() / 1.3, dts.max() * 1.3, 50)
for ax, z in zip(np.atleast_1d(axes), zetas):
    for r in (r for r in rows if r["zeta"] == z):
        if not r["stable"]:
            ax.plot(r["dt"], r["k_p"], "x", color="tab:red", ms=7)
        elif not r["penetration_free"]:
            ax.plot(r["dt"], r["k_p"], "^", color="tab:orange", ms=6)
        else:
            ax.plot(r["dt"], r["k_p"], "o", color="tab:green", ms=5)
    ax.plot(line, 0.25 * m_min / line**2, "k-", lw=1, label="bound 0.25 m_min/dt^2")
    ax.plot(line, 0.125 * m_min / line**2, "k--", lw=0.8, label="0.5 x bound")
    ax.plot(line, 4 * m_min / line**2, "k:", lw=0.8, label="single spring 4 m_min/dt^2")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("dt [s]")
    ax.set_title(f"zeta = {z:g}", fontsize=9)
    ax.grid(True, which="both", lw=0.3)
np.atleast_1d(axes)[0].set_ylabel("k_p [N/m]")
ax = np.atleast_1d(axes)[0]
ax.plot([], [], "o", color="tab:green", label="stable, penetration-free")
ax.plot([], [], "x", color="tab:red", label="unstable (energy +10 %)")
ax.plot([], [], "^", color="tab:orange", label="penetrating")
ax.legend(fontsize=6, loc="lower left")
fig.suptitle("contact_stability_map: sheet drop, dt / membrane bound in {0.25, 0.5, 0.9}", fontsize=9)
fig.tight_layout()
fig.savefig(png, dpi=130)
