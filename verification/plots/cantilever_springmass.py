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
fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.6), gridspec_kw={"width_ratios": [1.6, 1]})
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
for rows, mark in ((steady, "o"), (other, "x")):
    T = col(rows, "T")
    ax2.plot(T, [a / b for a, b in zip(col(rows, "slope"), col(rows, "slope_exact"))], mark + "-", color="C0",
             ms=4, label="clamped cantilever Y'(ξ) / exact" if mark == "o" else None)
    ax2.plot(T, [a / b for a, b in zip(col(rows, "segment"), col(rows, "segment_exact"))], mark + "-", color="C2",
             ms=4, label="interior segment ξ 0.2 … 0.9 / exact" if mark == "o" else None)
ax2.axhspan(0.9, 1.1, color="grey", alpha=0.15, lw=0)
ax2.axvline(0.5, color="grey", lw=0.5)
ax2.set_xlabel("T")
ax2.set_ylabel("measured / exact (stress criterion)")
ax2.set_title("Ratio to the exact law (band: ±10 %)")
ax2.grid(True, lw=0.3)
ax2.legend(fontsize=7, loc="upper left")
fig.tight_layout()
fig.savefig(png, dpi=130)
