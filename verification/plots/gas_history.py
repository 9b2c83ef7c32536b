"""Time histories: gas_history.py CSV XCOL YCOLS(comma) TITLE YLABEL PNG."""
import csv
import sys

import matplotlib.pyplot as plt

path, xcol, ycols, title, ylabel, png = sys.argv[1:7]
rows = list(csv.DictReader(open(path)))
x = [float(r[xcol]) for r in rows]
fig, ax = plt.subplots(figsize=(6.5, 4.2))
for i, c in enumerate(ycols.split(",")):
    ax.plot(x, [float(r[c]) for r in rows], "-" if i == 0 else "--", label=c)
ax.set_xlabel(xcol + " [s]")
ax.set_ylabel(ylabel)
ax.set_title(title)
ax.grid(True, lw=0.3)
ax.legend()
fig.tight_layout()
fig.savefig(png, dpi=130)
