"""Thrown sheets: contact_momentum.py FRICTIONLESS_CSV FRICTION_CSV PNG.

Top: |sum m v| / sum m |v| (with the 1e-12 limit) and the active pairs. Bottom: relative change
of |L| and of the discrete invariant |sum m x_n x v_{n+1/2}| after the throw (t >= 2 ms); the CSV
holds 12 digits, so a curve conserved beyond that sits on the 1e-18 floor."""
import csv
import sys

import matplotlib.pyplot as plt


def load(path):
    rows = list(csv.DictReader(open(path)))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


a, b, png = load(sys.argv[1]), load(sys.argv[2]), sys.argv[3]
ms = lambda d: [t * 1e3 for t in d["time"]]
ratio = lambda d, k, s: [x / y if y > 0 else 0.0 for x, y in zip(d[k], d[s])]
fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
a1.semilogy(ms(a), [max(v, 1e-20) for v in ratio(a, "momentum", "momentum_scale")], label="|P| / sum m|v|, mu = 0")
a1.semilogy(ms(b), [max(v, 1e-20) for v in ratio(b, "momentum", "momentum_scale")], "--", label="|P| / sum m|v|, mu = 0.3")
a1.axhline(1e-12, color="tab:red", ls="--", lw=0.8, label="limit 1e-12")
a1.set_ylabel("linear momentum [-]")
a1.legend(fontsize=7, loc="upper left")
a1.grid(True, lw=0.3)
t = a1.twinx()
t.plot(ms(a), a["active_pairs"], color="0.6", lw=0.8)
t.set_ylabel("active pairs (mu = 0)", color="0.5")
def drift(d, key):
    i0 = next(i for i, t in enumerate(d["time"]) if t >= 2e-3)  # first force-free sample
    ref = d[key][i0]
    return [t * 1e3 for t in d["time"][i0:]], [max(abs(v / ref - 1), 1e-18) for v in d[key][i0:]]


for d, key, style, lab in ((a, "angular", "-", "|L(v_n)|, mu = 0"),
                           (a, "angular_discrete", "--", "|sum m x_n x v_(n+1/2)|, mu = 0"),
                           (b, "angular", ":", "|L(v_n)|, mu = 0.3 (friction: not conserved)")):
    a2.semilogy(*drift(d, key), style, label=lab)
a2.set_ylabel("| |L| / |L(2 ms)| - 1 |")
a2.set_xlabel("time [ms] (throw force on until 2 ms)")
a2.legend(fontsize=7)
a2.grid(True, lw=0.3)
fig.suptitle("contact_momentum: two sheets thrown at each other", fontsize=9)
fig.tight_layout()
fig.savefig(png, dpi=130)
