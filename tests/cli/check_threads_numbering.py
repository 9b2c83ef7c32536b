"""check_threads_numbering.py INFLATE SCENE WORKDIR: threads and renumbering (issue #17 items 1-2).

Runs the main job's scene (gas inflow, velcro opening, self-contact in the fold, lids, point masses,
held rim, DXF output), shortened to ~450 steps, with every loop on threads (--parallel-min 0):
  1. spring-mass on 1 and on 2 threads: every output file byte for byte (summary.json without
     its wall times), so the threaded kernels are bit-identical for any thread count;
  2. the same for the FE explicit solver (--solver fem);
  3. the solvers' Hilbert numbering (default) against the mesh's own (solver.node_order "input"):
     the same files, every number within round-off-level tolerances (1e-8 of each column's or
     field's scale; the summation orders differ), the .vtu points and cells identical (both are
     written in the user's numbering).
Then 1-3 again on a staged clamped disc with cables (the nodes a model appends after the mesh's,
ends given by a user node index, a nearest node, a group and an anchor; selections, stage
forces and held dofs, kinetic damping): its .vtu line cells too are in the user's numbering.
The FE runs give the same bytes with deal.II on one thread (DEAL_II_NUM_THREADS=1), also on a
structured two-part cylinder whose renumbered cells are translations of their neighbours.
Last, a scene path with blanks and shell metacharacters survives the program's restart with
OMP_WAIT_POLICY (apps/main.cpp: execv, no shell)."""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import meshio

from machine_time import is_machine_key, output_files, same_outputs

inflate, base_scene, work = sys.argv[1:4]
inflate = os.path.abspath(inflate)
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
TOL = 1e-8


def write_scene(name, s):
    path = os.path.join(work, name)
    json.dump(s, open(path, "w"), indent=1)
    return path


def run(name, path, threads, *extra, env=None):
    d = os.path.join(work, name)
    subprocess.run([inflate, "run", path, "-o", d, "--quiet", "--threads", str(threads), "--parallel-min", "0", *extra],
                   check=True, env=env)
    return d


def files(d):
    return output_files(d, skip=("scene.json",))  # scene.json names its own file


def same_bytes(da, db, what="1 and 2 threads"):
    return same_outputs(da, db, what, skip=("scene.json",))


def threads_identical(label, path, *extra):
    """1 and 2 threads: every output byte (spring-mass and FE); the FE run also with deal.II on one
    thread (DEAL_II_NUM_THREADS=1, as in inflate_fem_mpi or on a one-core machine)."""
    out = {}
    for solver in ("springmass", "fem"):
        d1 = run(f"{label}_{solver}_1", path, 1, "--solver", solver, *extra)
        d2 = run(f"{label}_{solver}_2", path, 2, "--solver", solver, *extra)
        names = same_bytes(d1, d2)
        if solver == "fem":
            same_bytes(d1, run(f"{label}_{solver}_dealii_1", path, 2, "--solver", solver, *extra,
                               env=dict(os.environ, DEAL_II_NUM_THREADS="1")), "deal.II threads and one")
        print(f"threads: {label}, {solver}, {len(names)} files identical on 1 and 2 threads" +
              (" and with deal.II on one thread" if solver == "fem" else ""))
        out[solver] = (d1, names)
    return out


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

    load = "gauge_pressure" if "gauge_pressure" in col else None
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
            if name == "residual" and (load is None or abs(float(a_rows[k][col[load]])) < 1.0):
                continue
            worst = max(worst, abs(x - y) / (scale if name != "residual" else max(abs(x), abs(y))))
    assert worst <= TOL, f"{what}: largest difference {worst:.3g} of the column scale"
    return worst


def numberings_agree(label, hilbert_dir, input_dir, coordinate_scale):
    """The Hilbert-numbered run against the mesh's own numbering: every file, within TOL."""
    names = files(hilbert_dir)
    assert files(input_dir) == names
    report = []
    ha = list(csv.reader(open(os.path.join(hilbert_dir, "history.csv"))))
    hb = list(csv.reader(open(os.path.join(input_dir, "history.csv"))))
    assert ha[0] == hb[0]
    report.append(("history.csv", close_tables(ha[0], ha[1:], hb[1:], "history.csv")))
    sa = json.load(open(os.path.join(hilbert_dir, "summary.json")))
    sb = json.load(open(os.path.join(input_dir, "summary.json")))
    assert sa["node_order"] == "hilbert" and sb["node_order"] == "input"
    worst = 0.0
    for k, v in sa.items():
        if is_machine_key(k) or k in ("node_order", "scene") or isinstance(v, (str, list, dict, bool)) or v is None:
            continue
        if k in ("energy_balance_error_rel", "residual_rel"):  # round-off over round-off near 0
            continue
        worst = max(worst, abs(v - sb[k]) / max(abs(v), abs(sb[k]), 1e-300))
    assert worst <= 1e-6, f"summary.json differs by {worst}"  # relative per key
    report.append(("summary.json", worst))
    # The .vtu states: points and cells identical; each field (per cell block: triangles, cable
    # lines) within TOL of its scale over the run, its largest value in any state (as the history
    # columns): in a relaxed state the velocity and acceleration are the round-off of forces in
    # balance, whose own largest value is no scale.
    states = [n for n in names if n.endswith(".vtu")]
    meshes = {n: (meshio.read(os.path.join(hilbert_dir, n)), meshio.read(os.path.join(input_dir, n))) for n in states}

    def blocks(data, key):
        return data[key] if isinstance(data[key], list) else [data[key]]

    scale = {}
    for ma, mb in meshes.values():
        for kind, fa, fb in (("point", ma.point_data, mb.point_data), ("cell", ma.cell_data, mb.cell_data)):
            for key in fa:
                for j, (pa, pb) in enumerate(zip(blocks(fa, key), blocks(fb, key))):
                    s_ = max(abs(pa).max(initial=0), abs(pb).max(initial=0))
                    scale[kind, key, j] = max(scale.get((kind, key, j), 1e-300), s_)
    for name in states:
        ma, mb = meshes[name]
        assert (ma.points == mb.points).all(), f"{name}: points differ (not in the user's numbering?)"
        assert [c.type for c in ma.cells] == [c.type for c in mb.cells], f"{name}: cell types differ"
        for ca, cb in zip(ma.cells, mb.cells):
            assert (ca.data == cb.data).all(), f"{name}: {ca.type} cells differ"
        w = 0.0
        for kind, fa, fb in (("point", ma.point_data, mb.point_data), ("cell", ma.cell_data, mb.cell_data)):
            for key in fa:
                for j, (pa, pb) in enumerate(zip(blocks(fa, key), blocks(fb, key))):
                    d = abs(pa - pb)
                    if key == "wrinkle_state":  # a state at its threshold may flip on round-off
                        assert (d > 0).mean() < 0.01, f"{name}: wrinkle states differ in {(d > 0).mean():.3%} of the cells"
                        continue
                    w = max(w, d.max(initial=0) / scale[kind, key, j])
        assert w <= TOL, f"{name}: largest field difference {w:.3g} of its scale"
        report.append((name, w))
    if "states.dxf" in names:
        la = [l.strip() for l in open(os.path.join(hilbert_dir, "states.dxf"))]
        lb = [l.strip() for l in open(os.path.join(input_dir, "states.dxf"))]
        assert len(la) == len(lb)
        w = 0.0
        for x, y in zip(la, lb):
            try:
                fx, fy = float(x), float(y)
            except ValueError:
                assert x == y, (x, y)
                continue
            w = max(w, abs(fx - fy) / max(abs(fx), abs(fy), coordinate_scale))
        assert w <= TOL, f"states.dxf: largest difference {w:.3g}"
        report.append(("states.dxf", w))
    print(f"numbering: {label}, hilbert vs input, largest relative differences: " +
          ", ".join(f"{n} {v:.2g}" for n, v in report))
    return names


# 1. The main job's scene: gas, contact, lids, point masses, DXF.
scene = json.load(open(base_scene))
scene["time"]["end"] = 2e-3  # ~450 steps
scene["output"] = {"interval": 5e-4, "dxf": True}
out = threads_identical("tube", write_scene("scene.json", scene))
sm1, names = out["springmass"]
assert "series.pvd" in names and "states.dxf" in names and len([f for f in names if f.startswith("states/")]) >= 4
rows = list(csv.DictReader(open(os.path.join(sm1, "history.csv"))))
assert max(int(r["contact_pairs"]) for r in rows) > 0, "no contact in the run"
assert float(rows[-1]["p_gauge_c0"]) > 0, "no gas pressure in the run"

# The numbering comparison runs half as long: in this snapping fold with contact a round-off
# difference grows ~20x per 0.5 ms (1e-15 of the displacement at 0.5 ms, 5e-11 at 2 ms; the same
# growth between any two summation orders), so 1 ms keeps every output within TOL.
short = json.loads(json.dumps(scene))
short["time"]["end"] = 1e-3
short["output"] = {"interval": 2.5e-4, "dxf": True}
hilbert_short = write_scene("scene_short.json", short)
short.setdefault("solver", {})["node_order"] = "input"
natural = write_scene("scene_input.json", short)
numberings_agree("tube", run("tube_hilbert", hilbert_short, 1), run("tube_input", natural, 1), 0.2)  # 0.2 m: the tube's length

# 2. A staged clamped disc with cables: a tie from the centre to an anchor below, and a cable
#    between two membrane nodes, one named by its user index (K), the other the node nearest a
#    point; a push on a selection, then that selection held; kinetic damping on it.
K = 40  # the chord's "from" node in tests/cli/scenes/staged_cables.json (shared with check_resume.py)
cabled = json.load(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "scenes", "staged_cables.json")))
assert cabled["cables"][1]["from"] == {"node": K}
out = threads_identical("cables", write_scene("cables.json", cabled))
c1, names = out["springmass"]
summary = json.load(open(os.path.join(c1, "summary.json")))
assert summary["stages_completed"] == 3 and summary["cable_nodes_added"] == 6, summary
assert summary["kinetic_damping_restarts"] > 0, "no kinetic-damping restart"
last = meshio.read(os.path.join(c1, sorted(n for n in names if n.endswith(".vtu"))[-1]))
lines = [c.data for c in last.cells if c.type == "line"][0]
assert K in lines[4] and len(lines) == 7, lines  # the chord's first segment starts at the user's node K
assert abs(last.point_data["displacement"][K]).max() > 1e-5, "node K does not move (a held rim node?)"
cabled_input = json.loads(json.dumps(cabled))
cabled_input["solver"] = {"node_order": "input"}
numberings_agree("cables", c1, run("cables_input", write_scene("cables_input.json", cabled_input), 1), 0.1)

# 3. A structured capped cylinder under pressure (two parts, two load regions): the renumbered
#    wall puts near-translated cells side by side, whose geometry deal.II on one thread would
#    take from the neighbour (fem_reference/membrane_fe.cpp); the FE bytes must not change.
cylinder = json.load(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "solvers", "scenes",
                                       "cylinder_two_part.json")))
cylinder["time"]["end"] = 5e-3
cylinder["output"] = {"interval": 2.5e-3}
threads_identical("cylinder", write_scene("cylinder.json", cylinder))

# 4. The restart that sets OMP_WAIT_POLICY passes argv to execv as it is: a scene path with
#    blanks, quotes and shell syntax runs, and the shell syntax does nothing. libgomp shows its
#    settings on stderr when loaded (OMP_DISPLAY_ENV verbose; its default policy spins 300000
#    times, passive 0): once with the default, then, after the restart, passive; a policy the
#    user set is kept, with no restart.
odd = os.path.join(work, "a b;$(touch SHELL_RAN)'\"")
os.makedirs(odd)
quick = json.loads(json.dumps(cabled))
quick["stages"] = [{"name": "inflate", "duration": 1e-3}]
quick_path = write_scene(os.path.join(odd, "s;$(touch SHELL_RAN).json"), quick)
env = {k: v for k, v in os.environ.items() if k != "OMP_WAIT_POLICY"}
env["OMP_DISPLAY_ENV"] = "verbose"
for policy, expected in ((None, ["'300000'", "'0'"]), ("active", ["'30000000000'"])):
    e = dict(env, **({"OMP_WAIT_POLICY": policy} if policy else {}))
    out_dir = os.path.join(odd, f"out `touch SHELL_RAN` {policy}")
    r = subprocess.run([inflate, "run", quick_path, "-o", out_dir, "--quiet"], cwd=work, env=e, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    spins = [l.split("=")[1].strip() for l in r.stderr.splitlines() if l.strip().startswith("GOMP_SPINCOUNT =")]
    assert spins == expected, (policy, spins)
    assert json.load(open(os.path.join(out_dir, "summary.json")))["complete"]
assert not any("SHELL_RAN" == n for _, _, ns in os.walk(work) for n in ns), "a shell ran a part of argv"
print("restart: OMP_WAIT_POLICY passive after one restart (a user's policy kept); a path with blanks and shell syntax ran unchanged")
