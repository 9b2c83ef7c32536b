"""Antenna snapshots from a triangle CSV (component, x0..z2):
fold_antenna_view.py CSV MODE ENV_RADIUS ENV_HEIGHT ENV_BOTTOM PNG, MODE = stowed | deployed | components."""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

path, mode, env_r, env_h, env_b, png = sys.argv[1:7]
env_r, env_h, env_b = float(env_r), float(env_h), float(env_b)
names = {0: "reflector", 1: "canopy", 2: "torus", 3: "strut 0", 4: "strut 1", 5: "strut 2"}
colors = {0: "tab:orange", 1: "tab:cyan", 2: "tab:red", 3: "tab:blue", 4: "tab:green", 5: "tab:purple"}
tris = {}
for r in csv.DictReader(open(path)):
    c = int(float(r["component"]))
    t = [[float(r[f"{a}{i}"]) for a in "xyz"] for i in range(3)]
    tris.setdefault(c, []).append(t)


def equal_axes(ax, pts):
    xs, ys, zs = zip(*pts)
    cx, cy, cz = [(max(v) + min(v)) / 2 for v in (xs, ys, zs)]
    half = max(max(v) - min(v) for v in (xs, ys, zs)) / 2 or 1.0
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)
    ax.set_zlim(cz - half, cz + half)


def draw3d(ax, comps, alpha=0.35, lw=0.2):
    pts = []
    for c in comps:
        polys = tris.get(c, [])
        ax.add_collection3d(Poly3DCollection(polys, facecolor=colors[c], edgecolor="k", linewidths=lw,
                                             alpha=alpha, label=names[c]))
        pts += [p for t in polys for p in t]
    equal_axes(ax, pts)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")


def draw2d(ax, comps, i, j):
    for c in comps:
        for t in tris.get(c, []):
            ax.fill([p[i] for p in t], [p[j] for p in t], facecolor=colors[c], edgecolor="k", lw=0.1, alpha=0.25)
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3)


allc = sorted(tris)
if mode == "components":
    fig = plt.figure(figsize=(14, 5))
    for k, (title, comps) in enumerate([("folded struts (Z-fold, 4 parts)", [3, 4, 5]),
                                         ("folded torus (polygon Z-fold, Eq 36-40)", [2]),
                                         ("folded lens (meridian + parallel folds)", [0, 1])]):
        ax = fig.add_subplot(1, 3, k + 1, projection="3d")
        draw3d(ax, comps, alpha=0.5)
        ax.set_title(title, fontsize=9)
elif mode == "stowed":
    fig = plt.figure(figsize=(15, 5.2))
    ax = fig.add_subplot(1, 3, 1, projection="3d")
    draw3d(ax, allc)
    ax.set_title("stowed antenna", fontsize=9)
    ax = fig.add_subplot(1, 3, 2)
    draw2d(ax, allc, 0, 2)
    ax.plot([-2, 2, 2, -2, -2], [env_b, env_b, env_b + 2.6, env_b + 2.6, env_b], "k--", lw=0.8,
            label="paper cylinder r = 2 m, h = 2.6 m")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(f"side view: envelope radius {env_r:.3f} m, height {env_h:.3f} m", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    ax = fig.add_subplot(1, 3, 3)
    draw2d(ax, allc, 0, 1)
    a = [2 * math.pi * k / 200 for k in range(201)]
    ax.plot([2 * math.cos(t) for t in a], [2 * math.sin(t) for t in a], "k--", lw=0.8)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("top view (dashed: r = 2 m)", fontsize=9)
else:
    fig = plt.figure(figsize=(12, 5.5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    draw3d(ax, allc, alpha=0.3)
    ax.set_title("deployed (reference) antenna", fontsize=9)
    ax = fig.add_subplot(1, 2, 2)
    draw2d(ax, allc, 0, 2)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title("side view", fontsize=9)
handles = [plt.Rectangle((0, 0), 1, 1, color=colors[c], alpha=0.6) for c in allc]
fig.legend(handles, [names[c] for c in allc], loc="lower center", ncol=len(allc), fontsize=8)
fig.tight_layout(rect=(0, 0.06, 1, 1))
fig.savefig(png, dpi=120)
