"""Spring-mass wrinkling cantilever vs the exact curve: cantilever_springmass.py POINTS EXACT XI PNG."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

points, exact, xi, png = sys.argv[1:5]
pts = list(csv.DictReader(open(points)))
ex = list(csv.DictReader(open(exact)))
col = lambda rows, c: [float(r[c]) for r in rows]
fig, ax = plt.subplots(figsize=(6.5, 4.6))
ax.plot(col(ex, "slope_xi"), col(ex, "T"), "k-", lw=1.8, label=f"exact, stress criterion (ν = 0), slope at ξ = {float(xi):.2f}")
ax.plot(col(ex, "tip_slope"), col(ex, "T"), "k:", lw=1, label="exact tip slope Y* (ξ = 1), stress criterion")
ax.plot(col(ex, "slope_xi_strain_criterion"), col(ex, "T"), "--", color="grey", lw=1,
        label="exact, strain criterion (ν = 0.3), ξ as measured")
steady = [r for r in pts if float(r["steady"]) > 0]
other = [r for r in pts if float(r["steady"]) == 0]
ax.plot(col(steady, "slope"), col(steady, "T"), "o", ms=4, label="spring-mass, tension field (steady stages)")
if other:
    ax.plot(col(other, "slope"), col(other, "T"), "x", color="red", label="no equilibrium (collapse)")
ax.axhline(0.5, color="grey", lw=0.5)
ax.set_xlim(0, 2.0)
ax.set_ylim(0, 1.12)
ax.set_xlabel("dimensionless slope Y' = (E t / p ℓ) tan ψ")
ax.set_ylabel("dimensionless base moment T = M / (π p r³)")
ax.set_title("Pressurised tube cantilever, tip load")
ax.grid(True, lw=0.3)
ax.legend(fontsize=7, loc="lower right")
fig.tight_layout()
fig.savefig(png, dpi=130)
