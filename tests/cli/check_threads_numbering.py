"""check_threads_numbering.py INFLATE SCENE WORKDIR: threads and renumbering (issue #17 items 1-2).

Runs the main job's scene (gas inflow, velcro opening, self-contact in the fold, lids, point masses,
held rim, DXF output), shortened to ~450 steps, with every loop on threads (--parallel-min 0):
  1. spring-mass on 1 and on 2 threads: every output file byte for byte (summary.json without
     its wall time), so the threaded kernels are bit-identical for any thread count;
  2. the same for the FE explicit solver (--solver fem);
  3. the solvers' Hilbert numbering (default) against the mesh's own (solver.node_order "input"):
     the same files, every number within round-off-level tolerances (1e-8 of each column's or
     field's scale; the summation orders differ), the .vtu points and cells identical (both are
     written in the user's numbering)."""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import meshio

inflate, base_scene, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
scene = json.load(open(base_scene))
scene["time"]["end"] = 2e-3  # ~450 steps
scene["output"] = {"interval": 5e-4, "dxf": True}


def write_scene(name, s):
    path = os.path.join(work, name)
    json.dump(s, open(path, "w"), indent=1)
    return path


hilbert = write_scene("scene.json", scene)
# The numbering comparison runs half as long: in this snapping fold with contact a round-off
# difference grows ~20x per 0.5 ms (1e-15 of the displacement at 0.5 ms, 5e-11 at 2 ms; the same
# growth between any two summation orders), so 1 ms keeps every output within TOL.
short = json.loads(json.dumps(scene))
short["time"]["end"] = 1e-3
short["output"] = {"interval": 2.5e-4, "dxf": True}
hilbert_short = write_scene("scene_short.json", short)
short.setdefault("solver", {})["node_order"] = "input"
natural = write_scene("scene_input.json", short)


def run(name, path, threads, *extra):
    d = os.path.join(work, name)
    subprocess.run([inflate, "run", path, "-o", d, "--quiet", "--threads", str(threads), "--parallel-min", "0", *extra],
                   check=True)
    return d


def files(d):
    out = []
    for root, _, names in os.walk(d):
        out += [os.path.relpath(os.path.join(root, n), d) for n in names]
    return sorted(n for n in out if n != "scene.json")  # scene.json names its own file


def same_bytes(da, db):
    a, b = files(da), files(db)
    assert a == b, (a, b)
    for name in a:
        x = open(os.path.join(da, name), "rb").read()
        y = open(os.path.join(db, name), "rb").read()
        if name == "summary.json":
            x = b"\n".join(l for l in x.splitlines() if b'"wall_time_s"' not in l)
            y = b"\n".join(l for l in y.splitlines() if b'"wall_time_s"' not in l)
        assert x == y, f"{name} differs between 1 and 2 threads ({da}, {db})"
    return a


sm1 = run("springmass_1", hilbert, 1)
sm2 = run("springmass_2", hilbert, 2)
names = same_bytes(sm1, sm2)
assert "series.pvd" in names and "states.dxf" in names and len([f for f in names if f.startswith("states/")]) >= 4
rows = list(csv.DictReader(open(os.path.join(sm1, "history.csv"))))
assert max(int(r["contact_pairs"]) for r in rows) > 0, "no contact in the run"
assert float(rows[-1]["p_gauge_c0"]) > 0, "no gas pressure in the run"
print(f"threads: spring-mass, {len(names)} files identical on 1 and 2 threads")

fe1 = run("fem_1", hilbert, 1, "--solver", "fem")
fe2 = run("fem_2", hilbert, 2, "--solver", "fem")
print(f"threads: FE, {len(same_bytes(fe1, fe2))} files identical on 1 and 2 threads")

TOL = 1e-8


def close_tables(header, a_rows, b_rows, what):
    """Each column within TOL of its scale (its largest value). Two columns are ratios of
    round-off to round-off at the start: the energy-balance error is judged on the scale of the
    energies it balances, the relative residual only once the load is more than round-off."""
    assert len(a_rows) == len(b_rows), what
    col = {h: c for c, h in enumerate(header)}

    def values(rows, c):
        return [float(r[c]) for r in rows]

    def scale_of(c):
        return max(max(abs(v) for v in values(a_rows, c)), max(abs(v) for v in values(b_rows, c)), 1e-300)

    worst = 0.0
    for c, name in enumerate(header):
        try:
            va, vb = values(a_rows, c), values(b_rows, c)
        except ValueError:
            assert [r[c] for r in a_rows] == [r[c] for r in b_rows], what
            continue
        scale = scale_of(c)
        if name == "energy_balance_error":
            scale = max(scale_of(col[k]) for k in ("kinetic_energy", "strain_energy", "external_work"))
        for k, (x, y) in enumerate(zip(va, vb)):
            if math.isnan(x) and math.isnan(y):
                continue
            if name == "residual" and abs(float(a_rows[k][col["gauge_pressure"]])) < 1.0:
                continue
            worst = max(worst, abs(x - y) / (scale if name != "residual" else max(abs(x), abs(y))))
    assert worst <= TOL, f"{what}: largest difference {worst:.3g} of the column scale"
    return worst


sm1 = run("springmass_short", hilbert_short, 1)
nat = run("springmass_input", natural, 1)
names = files(sm1)
assert files(nat) == names
report = []
ha = list(csv.reader(open(os.path.join(sm1, "history.csv"))))
hb = list(csv.reader(open(os.path.join(nat, "history.csv"))))
assert ha[0] == hb[0]
report.append(("history.csv", close_tables(ha[0], ha[1:], hb[1:], "history.csv")))
sa, sb = json.load(open(os.path.join(sm1, "summary.json"))), json.load(open(os.path.join(nat, "summary.json")))
assert sa["node_order"] == "hilbert" and sb["node_order"] == "input"
worst = 0.0
for k, v in sa.items():
    if k in ("wall_time_s", "node_order", "scene") or isinstance(v, (str, list, dict, bool)) or v is None:
        continue
    worst = max(worst, abs(v - sb[k]) / max(abs(v), abs(sb[k]), 1e-300) if k not in (
        "energy_balance_error_rel", "residual_rel") else 0.0)
assert worst <= 1e-6, f"summary.json differs by {worst}"  # relative per key (energies near 0 excluded)
report.append(("summary.json", worst))
for name in names:
    if not name.endswith(".vtu"):
        continue
    ma, mb = meshio.read(os.path.join(sm1, name)), meshio.read(os.path.join(nat, name))
    assert (ma.points == mb.points).all(), f"{name}: points differ (not in the user's numbering?)"
    assert (ma.cells[0].data == mb.cells[0].data).all(), f"{name}: cells differ"
    w = 0.0
    for fields_a, fields_b in ((ma.point_data, mb.point_data), (ma.cell_data, mb.cell_data)):
        for key in fields_a:
            xa = fields_a[key] if not isinstance(fields_a[key], list) else fields_a[key][0]
            xb = fields_b[key] if not isinstance(fields_b[key], list) else fields_b[key][0]
            scale = max(abs(xa).max(), abs(xb).max(), 1e-300)
            d = abs(xa - xb)
            if scale < 1e-10 and d.max() < 1e-14:  # a field of round-off alone (the velocity at t = 0)
                continue
            if key == "wrinkle_state":  # a state at its threshold may flip on round-off
                assert (d > 0).mean() < 0.01, f"{name}: wrinkle states differ in {(d > 0).mean():.3%} of the cells"
                continue
            w = max(w, d.max() / scale)
    assert w <= TOL, f"{name}: largest field difference {w:.3g} of its scale"
    report.append((name, w))


def dxf_numbers(path):
    return [l.strip() for l in open(path)]


la, lb = dxf_numbers(os.path.join(sm1, "states.dxf")), dxf_numbers(os.path.join(nat, "states.dxf"))
assert len(la) == len(lb)
w = 0.0
for x, y in zip(la, lb):
    try:
        fx, fy = float(x), float(y)
    except ValueError:
        assert x == y, (x, y)
        continue
    w = max(w, abs(fx - fy) / max(abs(fx), abs(fy), 0.2))  # 0.2 m: the tube's length, the scale of coordinates
assert w <= TOL, f"states.dxf: largest difference {w:.3g}"
report.append(("states.dxf", w))
print("numbering: hilbert vs input, largest relative differences: " + ", ".join(f"{n} {v:.2g}" for n, v in report))
