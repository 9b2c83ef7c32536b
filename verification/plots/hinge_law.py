"""Moment - tip slope of the wrinkling cantilever: hinge_law.py CSV A_FIT T_ONSET PNG."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

path, a_fit, t_on, png = sys.argv[1:5]
rows = list(csv.DictReader(open(path)))
col = lambda c: [float(r[c]) for r in rows]
y = col("tip_slope")
fig, ax = plt.subplots(figsize=(6.5, 4.6))
ax.plot(y, col("T_exact"), "k-", lw=2, label="exact  Y* = ∫₀¹ F(Ts) ds")
ax.plot(y, col("T_fit"), "-", label=f"fit  T = 1 − exp(−{float(a_fit):.3f} Y*)")
ax.plot(y, col("T_paper"), "--", label="paper  T = 1 − exp(−3.12 Y*)")
ax.plot(y, col("T_a2"), ":", label="small slope  T = 1 − exp(−2 Y*)")
ax.axhline(float(t_on), color="grey", lw=0.6)
ax.text(0.55, float(t_on) - 0.045, "wrinkling onset T = (1 − 2ν)/2", fontsize=8, color="grey")
ax.set_xlim(0, min(max(y), 2.0))
ax.set_ylim(0, 1.02)
ax.set_xlabel("dimensionless tip slope Y* = (E t / p ℓ) tan ψ")
ax.set_ylabel("dimensionless moment T = M / (π p r³)")
ax.set_title("Wrinkling pressurised cantilever (ν = 0.3)")
ax.grid(True, lw=0.3)
ax.legend(fontsize=8, loc="lower right")
fig.tight_layout()
fig.savefig(png, dpi=130)
