"""Several series on one log-log plot.

series_loglog.py TITLE XLABEL YLABEL [--slope P] CSV XCOL YCOL LABEL [CSV XCOL YCOL LABEL ...] PNG
Each CSV has a header line; rows whose x or y is not a positive finite number are skipped.
--slope P draws a reference line of slope P through the last point of the first series.
"""
import csv
import math
import sys

import matplotlib.pyplot as plt
from plot_common import finish

title, xlabel, ylabel = sys.argv[1:4]
png = sys.argv[-1]
rest = sys.argv[4:-1]
slope = None
if rest and rest[0] == "--slope":
    slope = float(rest[1])
    rest = rest[2:]
fig, ax = plt.subplots(figsize=(6.4, 4.8))
markers = "osd^v<>"
first = None
for k in range(0, len(rest), 4):
    xcol, ycol = rest[k + 1], rest[k + 2]
    rows = list(csv.DictReader(open(rest[k])))
    pts = []
    for r in rows:
        try:
            x, y = float(r[xcol]), float(r[ycol])
        except (KeyError, ValueError):
            continue
        if x > 0 and y > 0 and math.isfinite(x) and math.isfinite(y):
            pts.append((x, y))
    if not pts:
        continue
    pts.sort()
    if first is None:
        first = pts
    ax.loglog([p[0] for p in pts], [p[1] for p in pts], markers[(k // 4) % len(markers)] + "-", label=rest[k + 3])
if slope is not None and first:
    x0, y0 = first[0]
    xs = [p[0] for p in first]
    ax.loglog(xs, [y0 * (x / x0) ** slope for x in xs], "k--", lw=0.8, label="slope %g" % slope)
finish(fig, ax, title, xlabel, ylabel, png)
