#!/usr/bin/env bash
# The command-line contract: exit codes 0/1/2, messages that name the file and the key, no output
# directory for bad input, outputs read back by independent readers.
# Usage: INFLATE=path/to/inflate PYTHON=/usr/bin/python3 test_cli.sh WORKDIR
source "$(dirname "$0")/harness.sh"

# expect_bad NAME EDIT KEY: the edited scene exits 2, the message names file and key, no DIR.
expect_bad() {
  local name="$1" edit="$2" key="$3"
  local scene="$work/$name.json"
  "$PYTHON" "$here/make_bad_scene.py" "$here/scenes/base.json" "$scene" "$edit"
  "$INFLATE" run "$scene" -o "$work/out_$name" --quiet 2>"$work/$name.err"
  local rc=$?
  if [ $rc -ne 2 ]; then bad "$name: exit code $rc, expected 2"; return; fi
  if ! grep -q "$name.json" "$work/$name.err"; then bad "$name: message does not name the file: $(cat "$work/$name.err")"; return; fi
  if ! grep -q -- "$key" "$work/$name.err"; then bad "$name: message does not name $key: $(cat "$work/$name.err")"; return; fi
  if [ -e "$work/out_$name" ]; then bad "$name: output directory was created for bad input"; return; fi
  ok
}

expect_bad unknown_key        's["material"]["youngs_modulos"] = 1e8' "material.youngs_modulos: unknown key"
expect_bad unknown_top_key    's["solvr"] = {}' "solvr: unknown key"
expect_bad wrong_type         's["material"]["thickness"] = "thin"' "material.thickness: must be a number"
expect_bad missing_required   'del s["material"]["density"]' "material.density: is required"
expect_bad missing_section    'del s["time"]' "time: is required"
expect_bad negative_E         's["material"]["youngs_modulus"] = -1' "material.youngs_modulus"
expect_bad zero_thickness     's["material"]["thickness"] = 0' "material.thickness"
expect_bad nu_too_large       's["material"]["poisson_ratio"] = 0.5' "material.poisson_ratio"
expect_bad nu_too_small       's["material"]["poisson_ratio"] = -1.2' "material.poisson_ratio"
expect_bad zero_density       's["material"]["density"] = 0' "material.density"
expect_bad zero_mesh_size     's["mesh"]["edge_length"] = 0' "mesh.edge_length"
expect_bad negative_mesh_size 's["mesh"]["edge_length"] = -0.01' "mesh.edge_length"
expect_bad zero_end_time      's["time"]["end"] = 0' "time.end"
expect_bad unstable_dt        's["time"]["dt"] = 1e-3' "time.dt"
expect_bad unknown_group      's["boundary"]["fixed"][0]["group"] = "edge"' "boundary.fixed\[0\].group"
expect_bad bad_components     's["boundary"]["fixed"][0]["components"] = "xw"' "boundary.fixed\[0\].components"
expect_bad bad_shape          's["mesh"]["shape"] = "cube"' "mesh.shape"
expect_bad bad_strain         's["membrane"] = {"strain": "hencky"}' "membrane.strain"
# parts and load regions (issue #13): errors name the part or the load, before DIR exists
expect_bad parts_and_material 's["parts"] = [{"groups": ["membrane"], "material": s["material"]}]' "parts: give either"
expect_bad part_unknown_group 's["parts"] = [{"groups": ["skin"], "material": s.pop("material")}]' "parts\[0\].groups: the mesh has no element group"
expect_bad part_bad_material  'm = s.pop("material"); m["thickness"] = -1; s["parts"] = [{"groups": ["membrane"], "material": m}]' "parts\[0\].material.thickness"
expect_bad load_unknown_group 's["pressure"] = [{"gauge": 1, "groups": ["skin"]}, {"gauge": 2}]' "pressure\[0\].groups"
expect_bad load_negative_start 's["pressure"]["start_time"] = -1' "pressure.start_time"
"$INFLATE" run "$work/missing.json" -o "$work/out_missing" --quiet 2>"$work/missing.err"
if [ $? -eq 2 ] && grep -q "missing.json" "$work/missing.err" && [ ! -e "$work/out_missing" ]; then ok; else bad "missing scene file"; fi
printf '{"mesh": ' > "$work/broken.json"
"$INFLATE" run "$work/broken.json" -o "$work/out_broken" --quiet 2>"$work/broken.err"
if [ $? -eq 2 ] && grep -q "not valid JSON" "$work/broken.err"; then ok; else bad "broken JSON: $(cat "$work/broken.err")"; fi

# A diverging run: exit 1, outputs kept, summary marked incomplete with a diagnostic.
"$PYTHON" "$here/make_bad_scene.py" "$here/scenes/base.json" "$work/diverge.json" \
  's["time"]["dt"] = 1e-4; s["time"]["allow_unstable_dt"] = True; s["time"]["end"] = 0.05'
"$INFLATE" run "$work/diverge.json" -o "$work/out_diverge" --quiet 2>"$work/diverge.err"
rc=$?
if [ $rc -eq 1 ] && "$PYTHON" -c "
import json, sys
s = json.load(open('$work/out_diverge/summary.json'))
assert s['complete'] is False and s['status'] == 'diverged' and 'diverged at t' in s['message'], s
assert s['states_written'] >= 1
" && grep -q "diverged" "$work/diverge.err" && [ -s "$work/out_diverge/history.csv" ]; then ok; else bad "diverging run: rc=$rc $(cat "$work/diverge.err")"; fi

# The FE solver has the same divergence rules (non-finite or energy balance): exit 1, outputs kept.
"$INFLATE" run "$work/diverge.json" -o "$work/out_diverge_fem" --solver fem --quiet 2>"$work/diverge_fem.err"
rc=$?
if [ $rc -eq 1 ] && "$PYTHON" -c "
import json
s = json.load(open('$work/out_diverge_fem/summary.json'))
assert s['complete'] is False and s['status'] == 'diverged' and 'diverged at t' in s['message'], s
assert s['solver'] == 'fem' and s['states_written'] >= 1
" && [ -s "$work/out_diverge_fem/history.csv" ]; then ok; else bad "diverging FE run: rc=$rc $(cat "$work/diverge_fem.err")"; fi

# --quiet is quiet for every solver (no Hencky line, no progress).
"$INFLATE" run "$here/scenes/base.json" -o "$work/out_quiet" --quiet 2>"$work/quiet.err"
rc=$?
if [ $rc -eq 0 ] && [ ! -s "$work/quiet.err" ] && [ -s "$work/out_quiet/scene.json" ]; then ok; else bad "quiet run: rc=$rc, stderr: $(cat "$work/quiet.err")"; fi

# A good run, read back by meshio.
"$INFLATE" run "$here/scenes/base.json" -o "$work/out_good" 2>"$work/good.err"
rc=$?
if [ $rc -eq 0 ] && grep -q "inflate run] finished" "$work/good.err" && "$PYTHON" "$here/check_outputs.py" "$work/out_good"; then ok; else bad "good run: rc=$rc"; fi

# inflate mesh: reference and folded .msh (same numbering) read back by meshio; bad folds exit 2.
"$INFLATE" mesh "$here/scenes/mesh_zfold.json" -o "$work/out_mesh" 2>"$work/mesh.err"
rc=$?
if [ $rc -eq 0 ] && "$PYTHON" -c "
import json, meshio, numpy as np
s = json.load(open('$work/out_mesh/summary.json'))
r = meshio.read('$work/out_mesh/reference.msh'); f = meshio.read('$work/out_mesh/folded.msh')
assert len(r.points) == len(f.points) == s['nodes'], (len(r.points), s['nodes'])
tr = [c.data for c in r.cells if c.type == 'triangle']; tf = [c.data for c in f.cells if c.type == 'triangle']
assert sum(len(c) for c in tr) == s['triangles']
assert all((a == b).all() for a, b in zip(tr, tf)), 'same connectivity'
assert np.abs(r.points - f.points).max() > 1e-3, 'folded differs'
assert s['intersecting_triangle_pairs'] == 0
assert abs(s['area_reference'] - 2 * np.pi * 0.012 * 0.2 - 2 * np.pi * 0.012**2) < 0.01 * s['area_reference']
"; then ok; else bad "inflate mesh: rc=$rc $(cat "$work/mesh.err")"; fi
"$PYTHON" "$here/make_bad_scene.py" "$here/scenes/mesh_zfold.json" "$work/bad_fold.json" 's["fold"]["fold_angles_deg"] = [200]'
"$INFLATE" mesh "$work/bad_fold.json" -o "$work/out_bad_fold" 2>"$work/bad_fold.err"
if [ $? -eq 2 ] && grep -q "bad_fold.json: fold: zfold.fold_angles_deg" "$work/bad_fold.err" && [ ! -e "$work/out_bad_fold" ]; then ok; else bad "bad fold angle: $(cat "$work/bad_fold.err")"; fi
"$PYTHON" "$here/make_bad_scene.py" "$here/scenes/mesh_zfold.json" "$work/bad_pattern.json" 's["fold"]["pattern"] = "origami"'
"$INFLATE" mesh "$work/bad_pattern.json" -o "$work/out_bad_pattern" 2>"$work/bad_pattern.err"
if [ $? -eq 2 ] && grep -q "fold.pattern" "$work/bad_pattern.err"; then ok; else bad "bad fold pattern: $(cat "$work/bad_pattern.err")"; fi

expect_bad_mesh() {
  local name="$1" base="$2" edit="$3" key="$4"
  "$PYTHON" "$here/make_bad_scene.py" "$here/scenes/$base" "$work/$name.json" "$edit"
  "$INFLATE" mesh "$work/$name.json" -o "$work/out_$name" 2>"$work/$name.err"
  local rc=$?
  if [ $rc -eq 2 ] && grep -q "$name.json" "$work/$name.err" && grep -q -- "$key" "$work/$name.err" && [ ! -e "$work/out_$name" ]; then ok;
  else bad "$name: rc=$rc $(cat "$work/$name.err")"; fi
}
expect_bad_mesh torus_two_links mesh_torus.json 's["fold"]["links"] = 2' "torusfold.links"
expect_bad_mesh torus_odd_links mesh_torus.json 's["fold"]["links"] = 7' "torusfold.links"
expect_bad_mesh spiral_overlap mesh_curve.json 's["fold"]["a"] = 0.001' "curvefold.a"
expect_bad_mesh too_many_compartments mesh_curve.json 's["mesh"]["compartments"] = 200' "mesh"
expect_bad_mesh negative_radius mesh_curve.json 's["mesh"]["radius"] = -0.01' "mesh.radius"
expect_bad_mesh fold_wrong_shape mesh_torus.json 's["fold"]["pattern"] = "zfold"' "fold.pattern"
for m in mesh_torus mesh_curve; do
  "$INFLATE" mesh "$here/scenes/$m.json" -o "$work/out_$m" 2>"$work/$m.err"
  if [ $? -eq 0 ] && "$PYTHON" -c "
import json; s = json.load(open('$work/out_$m/summary.json')); assert s['intersecting_triangle_pairs'] == 0, s
"; then ok; else bad "$m: $(cat "$work/$m.err")"; fi
done

# DXF output of a run: one layer per state, read back by ezdxf.
"$PYTHON" "$here/make_bad_scene.py" "$here/scenes/base.json" "$work/dxf.json" 's["output"]["dxf"] = True; s["output"]["vtu"] = False'
"$INFLATE" run "$work/dxf.json" -o "$work/out_dxf" --quiet 2>"$work/dxf.err"
rc=$?
if [ $rc -eq 0 ] && "$PYTHON" -c "
import json, ezdxf
s = json.load(open('$work/out_dxf/summary.json'))
doc = ezdxf.readfile('$work/out_dxf/states.dxf')
layers = [l.dxf.name for l in doc.layers if l.dxf.name.startswith('state_')]
assert len(layers) == s['states_written'] == s['dxf_layers'] >= 2, (layers, s['states_written'])
faces = [e for e in doc.modelspace() if e.dxftype() == '3DFACE']
assert len(faces) == s['triangles'] * len(layers), (len(faces), s['triangles'])
"; then ok; else bad "dxf output: rc=$rc $(cat "$work/dxf.err")"; fi

# No user path reaches a shell: an output folder with an apostrophe and shell text gets its plot
# and runs nothing (child processes by argv, process/run.hpp).
hostile="$work/x';touch $work/PWNED;'"
"$INFLATE" gas "$here/../../scenes/gas_two_chamber.json" -o "$hostile" --integrator rk8pd --quiet 2>"$work/hostile.err"
rc=$?
if [ $rc -eq 0 ] && [ ! -e "$work/PWNED" ] && [ -s "$hostile/pressures.png" ]; then ok; else bad "hostile output path: rc=$rc, PWNED $( [ -e "$work/PWNED" ] && echo created || echo absent), $(cat "$work/hostile.err")"; fi

# inflate gas: good run, bad input (exit 2, key named, no DIR), a failing integrator (exit 1).
gas_scene="$here/../../scenes/gas_two_chamber.json"
"$INFLATE" gas "$gas_scene" -o "$work/out_gas" --integrator rk8pd --quiet 2>"$work/gas.err"
rc=$?
if [ $rc -eq 0 ] && "$PYTHON" -c "
import json, csv
s = json.load(open('$work/out_gas/summary.json'))
assert s['integrator'] == 'rk8pd' and s['complete'] is True
assert abs(s['time_opening_chamber1_chamber2'] - 0.9) < 0.05, s
rows = list(csv.DictReader(open('$work/out_gas/gas.csv')))
assert abs(float(rows[-1]['P_chamber2']) - 101325 - 35000) < 700
" && [ -s "$work/out_gas/pressures.png" ]; then ok; else bad "inflate gas: rc=$rc $(cat "$work/gas.err")"; fi
expect_bad_gas() {
  local name="$1" edit="$2" key="$3"
  "$PYTHON" "$here/make_bad_scene.py" "$gas_scene" "$work/$name.json" "$edit"
  "$INFLATE" gas "$work/$name.json" -o "$work/out_$name" --quiet 2>"$work/$name.err"
  local rc=$?
  if [ $rc -eq 2 ] && grep -q "$name.json" "$work/$name.err" && grep -q -- "$key" "$work/$name.err" && [ ! -e "$work/out_$name" ]; then ok;
  else bad "$name: rc=$rc $(cat "$work/$name.err")"; fi
}
expect_bad_gas gas_negative_volume 's["gas"]["compartments"][0]["deployed_volume"] = -1' "gas.compartments\[0\].deployed_volume"
expect_bad_gas gas_negative_area 's["gas"]["connections"][0]["area"] = -1e-6' "gas.connections\[0\].area"
expect_bad_gas gas_bad_ratio 's["gas"]["connections"][0]["opening"]["ratio"] = 1.0' "gas.connections\[0\].opening.ratio"
expect_bad_gas gas_cold 's["gas"]["compartments"][1]["initial_temperature"] = -5' "gas.compartments\[1\].initial_temperature"
expect_bad_gas gas_weak_supply 's["gas"]["supply"]["pressure"] = 90000' "gas.supply.pressure"
expect_bad_gas gas_unknown_integrator 's["integrator"]["name"] = "euler"' "integrator.name"
expect_bad_gas gas_unknown_key 's["gas"]["compartments"][0]["colour"] = "red"' "gas.compartments\[0\].colour: unknown key"
"$PYTHON" "$here/make_bad_scene.py" "$gas_scene" "$work/gas_fail.json" 's["integrator"]["max_steps"] = 50'
"$INFLATE" gas "$work/gas_fail.json" -o "$work/out_gas_fail" --quiet 2>"$work/gas_fail.err"
rc=$?
if [ $rc -eq 1 ] && grep -q "cvode_bdf failed at t = " "$work/gas_fail.err" && grep -q "chamber1: P = " "$work/gas_fail.err" \
   && "$PYTHON" -c "
import json; s = json.load(open('$work/out_gas_fail/summary.json')); assert s['complete'] is False and 'failed' in s['message']
"; then ok; else bad "failing integrator: rc=$rc $(cat "$work/gas_fail.err")"; fi

# --solver fem: the base scene runs with the FE reference (same outputs, summary says so); a hinge
# with an unknown couple distribution is refused with exit 2 naming drives.hinges[0].couple, before
# any output exists.
"$INFLATE" run "$here/scenes/base.json" -o "$work/out_fem" --solver fem --quiet 2>"$work/fem.err"
rc=$?
if [ $rc -eq 0 ] && [ -s "$work/out_fem/series.pvd" ] && [ -s "$work/out_fem/history.csv" ] && "$PYTHON" -c "
import json; s = json.load(open('$work/out_fem/summary.json')); assert s['solver'] == 'fem' and s['complete'] is True, s
"; then ok; else bad "--solver fem run: rc=$rc $(cat "$work/fem.err")"; fi
"$PYTHON" "$here/make_bad_scene.py" "$here/../../scenes/one_fold_tube.json" "$work/fem_gas.json" \
  's["drives"]["hinges"][0] = {"fold_z": 0.1, "downstream": "c1", "link_length": 0.1, "couple": "tip"}'
"$INFLATE" run "$work/fem_gas.json" -o "$work/out_fem_gas" --solver fem --quiet 2>"$work/fem_gas.err"
rc=$?
if [ $rc -eq 2 ] && grep -q "fem_gas.json: drives.hinges\[0\].couple: " "$work/fem_gas.err" && [ ! -e "$work/out_fem_gas" ]; then ok; else bad "hinge with a bad couple: rc=$rc $(cat "$work/fem_gas.err")"; fi

# Cables (scenes/cable_tied_disc.json): the run writes the cable columns and summary keys, the
# .vtu carries the segments as line cells with cable_tension (read by meshio); a bad cable key is
# refused with exit 2 naming it, before any output exists.
"$INFLATE" run "$here/../../scenes/cable_tied_disc.json" -o "$work/out_cable" --quiet 2>"$work/cable.err"
rc=$?
if [ $rc -eq 0 ] && head -1 "$work/out_cable/history.csv" | grep -q "cable_strain_energy,cable_max_tension,tension_max_tie" && "$PYTHON" -c "
import json, meshio
s = json.load(open('$work/out_cable/summary.json'))
assert s['complete'] is True and s['cables'] == ['tie'] and s['cable_segments'] == 4 and s['cable_max_tension'] > 1, s
m = meshio.read('$work/out_cable/states/state_0001.vtu')
lines = [c for c in m.cells if c.type == 'line']
assert len(lines) == 1 and len(lines[0].data) == 4, m.cells
k = [c.type for c in m.cells].index('line')
assert (m.cell_data['cable_tension'][k] >= 0).all() and (m.cell_data['cable_tension'][1 - k] == 0).all()
"; then ok; else bad "cable scene: rc=$rc $(cat "$work/cable.err")"; fi
"$PYTHON" "$here/make_bad_scene.py" "$here/../../scenes/cable_tied_disc.json" "$work/cable_bad.json" \
  's["cables"][0]["to"] = {"anchor": [0, 0]}'
"$INFLATE" run "$work/cable_bad.json" -o "$work/out_cable_bad" --quiet 2>"$work/cable_bad.err"
rc=$?
if [ $rc -eq 2 ] && grep -q "cable_bad.json: cables\[0\].to.anchor: must be an array of 3 numbers" "$work/cable_bad.err" && [ ! -e "$work/out_cable_bad" ]; then ok; else bad "bad cable end: rc=$rc $(cat "$work/cable_bad.err")"; fi

# The distributed FE worker (INFLATE_FEM_MPI) without mpirun: one rank (MPI singleton), the
# parallel output record; a gas scene is refused with exit 2 naming gas, before any output; so is
# a scene with cables (naming cables).
if [ -n "${INFLATE_FEM_MPI:-}" ]; then
  "$INFLATE_FEM_MPI" "$here/scenes/base.json" -o "$work/out_mpi" --quiet 2>"$work/mpi.err"
  rc=$?
  if [ $rc -eq 0 ] && [ -s "$work/out_mpi/series.pvd" ] && [ -s "$work/out_mpi/states/state_0000.pvtu" ] \
     && [ -s "$work/out_mpi/states/state_0000.0.vtu" ] && [ -s "$work/out_mpi/positions.csv" ] && "$PYTHON" -c "
import json; s = json.load(open('$work/out_mpi/summary.json')); assert s['solver'] == 'fem_mpi' and s['complete'] is True and s['ranks'] == 1, s
"; then ok; else bad "inflate_fem_mpi on one rank: rc=$rc $(cat "$work/mpi.err")"; fi
  "$INFLATE_FEM_MPI" "$here/../../scenes/one_fold_tube.json" -o "$work/out_mpi_gas" --quiet 2>"$work/mpi_gas.err"
  rc=$?
  if [ $rc -eq 2 ] && grep -q "one_fold_tube.json: gas: " "$work/mpi_gas.err" && [ ! -e "$work/out_mpi_gas" ]; then ok; else bad "inflate_fem_mpi with a gas scene: rc=$rc $(cat "$work/mpi_gas.err")"; fi
  "$INFLATE_FEM_MPI" "$here/../../scenes/cable_tied_disc.json" -o "$work/out_mpi_cable" --quiet 2>"$work/mpi_cable.err"
  rc=$?
  if [ $rc -eq 2 ] && grep -q "cable_tied_disc.json: cables: " "$work/mpi_cable.err" && [ ! -e "$work/out_mpi_cable" ]; then ok; else bad "inflate_fem_mpi with cables: rc=$rc $(cat "$work/mpi_cable.err")"; fi
  if "$INFLATE_FEM_MPI" --help >/dev/null; then ok; else bad "inflate_fem_mpi --help"; fi
fi

# Help and the case list.
if "$INFLATE" --help >/dev/null && "$INFLATE" run --help >/dev/null && "$INFLATE" verify --help >/dev/null; then ok; else bad "--help"; fi
list=$("$INFLATE" verify --list)
for id in hencky capped_cylinder timestep_stability fem_mpi; do
  if echo "$list" | grep -q "^$id"; then ok; else bad "verify --list lacks $id"; fi
done
"$INFLATE" verify no_such_case -o "$work/v" --quiet 2>"$work/v.err"
if [ $? -eq 2 ] && grep -q "no_such_case" "$work/v.err"; then ok; else bad "unknown case id"; fi

echo "cli: $passed passed, $failed failed"
[ $failed -eq 0 ]
