"""Sheet drop: contact_drop.py REST_CSV UNDAMPED_LOW_CSV UNDAMPED_BOUND_CSV PNG.

Top: mean and min gap / h* of the resting run (k_p = 0.1 k_stable, zeta = 1). Bottom: (E - E0)/E0
of the undamped runs at 0.1 x and 1 x the stability-bound stiffness, with the 1 % limit."""
import csv
import sys

import matplotlib.pyplot as plt


def load(path):
    rows = list(csv.DictReader(open(path)))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


rest, low, bound, png = load(sys.argv[1]), load(sys.argv[2]), load(sys.argv[3]), sys.argv[4]
fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
ms = lambda d: [t * 1e3 for t in d["time"]]
a1.plot(ms(rest), rest["mean_gap_over_h"], label="rest run: mean gap (k = 0.1 k_stable, zeta = 1)")
a1.plot(ms(rest), rest["min_gap_over_h"], "--", label="rest run: min gap")
a1.plot(ms(low), low["mean_gap_over_h"], ":", label="undamped, k = 0.1 k_stable: mean gap")
a1.axhline(1.0, color="k", lw=0.8)
a1.axhspan(0.9, 1.1, color="tab:green", alpha=0.15, label="h* +- 10 %")
a1.set_ylabel("gap / h*")
a1.legend(fontsize=7)
a1.grid(True, lw=0.3)
a2.plot(ms(low), [100 * e for e in low["total_over_E0_minus_1"]], label="undamped, k = 0.1 k_stable")
a2.plot(ms(bound), [100 * e for e in bound["total_over_E0_minus_1"]], label="undamped, k = k_stable")
a2.axhline(1.0, color="tab:red", ls="--", lw=0.8, label="+1 % limit")
a2.set_ylabel("(E - E0) / E0 [%]")
a2.set_xlabel("time [ms]")
a2.legend(fontsize=7)
a2.grid(True, lw=0.3)
fig.suptitle("contact_sheet_drop: sheet dropped on a fixed sheet (E = KE + strain + gravity + penalty)", fontsize=9)
fig.tight_layout()
fig.savefig(png, dpi=130)
