"""Deflected profile vs exact: profile.py NUMERICAL_CSV EXACT_CSV TITLE [LABEL] PNG (columns r, w)."""
import csv
import sys

import matplotlib.pyplot as plt

num, exact, title, png = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[-1]
label = sys.argv[4] if len(sys.argv) == 6 else "spring-mass nodes"
rn = [(float(r["r"]), float(r["w"])) for r in csv.DictReader(open(num))]
re = [(float(r["r"]), float(r["w"])) for r in csv.DictReader(open(exact))]
fig, ax = plt.subplots(figsize=(6, 4.5))
ax.plot([p[0] * 1e3 for p in rn], [p[1] * 1e3 for p in rn], ".", ms=2, label=label)
ax.plot([p[0] * 1e3 for p in re], [p[1] * 1e3 for p in re], "k-", lw=1, label="Hencky (exact, shooting)")
ax.set_xlabel("r [mm]")
ax.set_ylabel("deflection w [mm]")
ax.set_title(title)
ax.grid(True, lw=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(png, dpi=130)
