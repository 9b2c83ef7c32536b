"""Log-log convergence plot: convergence.py CSV XCOL YCOL TITLE XLABEL YLABEL PNG."""
import csv
import sys

import matplotlib.pyplot as plt
from plot_common import finish

path, xcol, ycol, title, xlabel, ylabel, png = sys.argv[1:8]
rows = list(csv.DictReader(open(path)))
x = [float(r[xcol]) for r in rows]
y = [float(r[ycol]) for r in rows]
fig, ax = plt.subplots(figsize=(6, 4.5))
ax.loglog(x, y, "o-", label="spring-mass (Green CST springs)")
ref = [y[-1] * (xi / x[-1]) ** 2 for xi in x]
ax.loglog(x, ref, "k--", lw=0.8, label="slope 2")
finish(fig, ax, title, xlabel, ylabel, png)
