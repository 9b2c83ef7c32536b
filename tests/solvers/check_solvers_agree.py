#!/usr/bin/env python3
"""Runs scenes (pressure, parts and load regions, gas, contact, hinges, lids, cables) through both solvers
of `inflate run` and checks that one run loop serves them: the history.csv columns and the
summary.json keys are the same, and the physics agrees within the known difference of the two
discretisations.

The two solvers are the same StVK constant-strain membrane (fem_cst_equivalence: equal forces to
round-off) with different lumped masses (angle-weighted vs row sums: the same total, a different
distribution). Their static equilibria are therefore the same discrete solution: steady states
agree to the steady tolerance. Their dynamics differ by the mass distribution: a deployment
agrees to a few per cent.

The distributed FE worker (third adapter of the loop), run on one rank without mpirun, must give
the serial FE run's history columns, a superset of its summary keys (ranks, timings) and the same
numbers to round-off, on the scenes it takes (prescribed pressure, parts, no gas or contact).

Usage: check_solvers_agree.py INFLATE SCENE_DIR WORK_DIR [INFLATE_FEM_MPI]
"""
import csv
import json
import pathlib
import subprocess
import sys

inflate, scenes, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
worker = sys.argv[4] if len(sys.argv) > 4 else None
work.mkdir(parents=True, exist_ok=True)

# Per scene: (summary key or history column at the end, relative tolerance between the solvers).
CHECKS = {
    # steady state of the clamped disc (steady tolerance 1e-7 x |u|): the same discrete equilibrium,
    # so the two agree to ~10x the tolerance (measured: 8e-10)
    "disc_pressure": [("displacement_centre_z", 1e-6), ("volume", 1e-6)],
    # two materials, two load regions with their own schedules, tension field, steady to 1e-6
    # (measured: 6e-11 .. 9e-8)
    "cylinder_two_part": [("volume", 1e-5), ("volume_pressure_0", 1e-5), ("strain_energy", 1e-5)],
    # gas-coupled folded tube (lids, contact, point mass, measured hinge) in its first 0.1 s, while
    # the released fold swings back: dynamics, where the two mass lumpings (angle weights vs row
    # sums, same total) shift the swing's phase. The filled volume and the tip follow the gas and
    # agree closely (measured 0.2 %, 0.5 %); the fold angle carries the phase (measured 5 %). The
    # chamber's gauge pressure, which oscillates about zero while the fold swings, is not compared.
    "tube_gas_contact_hinge": [("volume_c0", 0.01), ("tip_z", 0.01), ("fold_angle_deg_0", 0.1)],
    # a clamped disc under pressure tied at its centre to an anchor below by a 4-segment cable
    # (papers/cables.md): the one cable code in both solvers, steady to 1e-8, so the same discrete
    # equilibrium (measured: centre 3e-10, tension 2e-10)
    "disc_cable_tie": [("displacement_centre_z", 1e-6), ("cable_max_tension", 1e-6), ("cable_strain_energy", 1e-5),
                       ("volume", 1e-6)],
}
# keys whose values are solver-specific by nature (they exist in both)
failed = 0


def fail(msg):
    global failed
    failed += 1
    print("FAIL:", msg)


def last_row(path):
    rows = list(csv.DictReader(open(path)))
    return rows[0].keys(), rows[-1]


for name, checks in CHECKS.items():
    out = {}
    for solver in ("springmass", "fem"):
        d = work / f"{name}_{solver}"
        r = subprocess.run([inflate, "run", str(scenes / f"{name}.json"), "-o", str(d), "--solver", solver, "--quiet"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"{name} --solver {solver}: exit {r.returncode}: {r.stderr.strip()}")
            continue
        summary = json.load(open(d / "summary.json"))
        header, row = last_row(d / "history.csv")
        out[solver] = (summary, list(header), row, d)
    if len(out) != 2:
        continue
    (s_sm, h_sm, r_sm, d_sm), (s_fe, h_fe, r_fe, d_fe) = out["springmass"], out["fem"]
    if h_sm != h_fe:
        fail(f"{name}: history columns differ: {sorted(set(h_sm) ^ set(h_fe))}")
    if set(s_sm) != set(s_fe):
        fail(f"{name}: summary keys differ: {sorted(set(s_sm) ^ set(s_fe))}")
    if s_sm["status"] != s_fe["status"]:
        fail(f"{name}: status {s_sm['status']} vs {s_fe['status']}")
    for f in ("states.dxf",):
        if (d_sm / f).exists() != (d_fe / f).exists():
            fail(f"{name}: {f} written by one solver only")
    for key, tol in checks:
        a = s_sm[key] if key in s_sm else float(r_sm[key])
        b = s_fe[key] if key in s_fe else float(r_fe[key])
        rel = abs(a - b) / max(abs(a), abs(b), 1e-300)
        ok = rel <= tol
        print(f"{name}: {key}: springmass {a:.8g}, fem {b:.8g}, relative difference {rel:.2e} (limit {tol:g})"
              f"{'' if ok else '  <-- FAIL'}")
        if not ok:
            failed += 1
    print(f"{name}: {len(h_sm)} history columns, {len(s_sm)} summary keys, status {s_sm['status']}; "
          f"steps {s_sm['steps']} / {s_fe['steps']}")

# The distributed FE run on one rank against the serial FE run of the same scene.
MPI_SCENES = ["disc_pressure", "cylinder_two_part"]
for name in MPI_SCENES if worker else []:
    d = work / f"{name}_fem_mpi"
    r = subprocess.run([worker, str(scenes / f"{name}.json"), "-o", str(d), "--quiet"], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{name} inflate_fem_mpi: exit {r.returncode}: {r.stderr.strip()}")
        continue
    s_fe = json.load(open(work / f"{name}_fem" / "summary.json"))
    s_mpi = json.load(open(d / "summary.json"))
    h_fe, r_fe = last_row(work / f"{name}_fem" / "history.csv")
    h_mpi, r_mpi = last_row(d / "history.csv")
    if list(h_fe) != list(h_mpi):
        fail(f"{name}: fem_mpi history columns differ: {sorted(set(h_fe) ^ set(h_mpi))}")
    if not set(s_fe) <= set(s_mpi):
        fail(f"{name}: fem_mpi summary lacks {sorted(set(s_fe) - set(s_mpi))}")
    for key in ("steps", "status"):
        if s_fe[key] != s_mpi[key]:
            fail(f"{name}: fem_mpi {key} {s_mpi[key]} vs {s_fe[key]}")
    for key in ("volume", "strain_energy", "kinetic_energy", "external_work"):
        a, b = s_fe[key], s_mpi[key]
        rel = abs(a - b) / max(abs(a), abs(b), 1e-300)
        print(f"{name}: {key}: fem {a:.12g}, fem_mpi (1 rank) {b:.12g}, relative difference {rel:.1e} (limit 1e-10)")
        if rel > 1e-10:
            fail(f"{name}: fem_mpi {key} differs by {rel:.1e}")

print(f"solvers agree: {len(CHECKS) * 2 + (len(MPI_SCENES) if worker else 0)} runs, {failed} failures")
sys.exit(1 if failed else 0)
