"""The hanging cable: cable_catenary_shape.py NODES_CSV EXACT_CSV PNG (nodes: segments, x, z; exact: x, z)."""
import csv
import sys

import matplotlib.pyplot as plt
from plot_common import finish

nodes, exact, png = sys.argv[1], sys.argv[2], sys.argv[3]
fig, ax = plt.subplots(figsize=(6.4, 4.0))
ex = [(float(r["x"]), float(r["z"])) for r in csv.DictReader(open(exact))]
ax.plot([p[0] for p in ex], [p[1] for p in ex], "k-", lw=1, label="exact elastic catenary (Eq C6-C7)")
by_n = {}
for r in csv.DictReader(open(nodes)):
    by_n.setdefault(int(float(r["segments"])), []).append((float(r["x"]), float(r["z"])))
for n, pts in sorted(by_n.items()):
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o--", ms=4, lw=0.8, label=f"{n} segments (spring-mass run)")
ax.set_aspect("equal")
finish(fig, ax, "Cable hanging under gravity between two supports", "x [m]", "z [m]", png)
