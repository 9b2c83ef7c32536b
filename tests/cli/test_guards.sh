#!/usr/bin/env bash
# Regression tests of issue #16: nothing crashes, hangs, counts wrong or loses outputs. Every bad
# input below exits 2 with "FILE: KEY: problem" before any output folder exists; the limits name
# the estimate and --allow-large; valid scenes that were wrongly declared failed now finish.
# Each case takes well under a second (no guarded scene is ever run to its size).
# Usage: INFLATE=path/to/inflate PYTHON=/usr/bin/python3 test_guards.sh WORKDIR
source "$(dirname "$0")/harness.sh"
scenes="$here/../../scenes"
edit() { "$PYTHON" "$here/make_bad_scene.py" "$1" "$work/$2.json" "$3"; }

# refused SUBCOMMAND NAME KEY TEXT [ARGS...]: $work/NAME.json exits 2, the message names the file,
# the key and TEXT, and neither the output folder nor a crash report exists.
refused() {
  local cmd="$1" name="$2" key="$3" text="$4"
  shift 4
  local quiet=--quiet
  [ "$cmd" = mesh ] && quiet=  # inflate mesh prints one line and has no --quiet
  "$INFLATE" "$cmd" "$work/$name.json" -o "$work/out_$name" $quiet "$@" 2>"$work/$name.err"
  local rc=$?
  local msg
  msg="$(cat "$work/$name.err")"
  if [ $rc -ne 2 ]; then bad "$name: exit code $rc, expected 2: $msg"; return; fi
  if ! grep -qF "$name.json: $key: " "$work/$name.err"; then bad "$name: message does not name FILE: $key: $msg"; return; fi
  if ! grep -qF -- "$text" "$work/$name.err"; then bad "$name: message lacks \"$text\": $msg"; return; fi
  if grep -qF -- "-2147483648" "$work/$name.err"; then bad "$name: message shows an overflowed integer: $msg"; return; fi
  if [ -e "$work/out_$name" ]; then bad "$name: the output folder was created for bad input"; return; fi
  ok
}
summary_is() {  # summary_is DIR PYTHON-CONDITION-ON-s (DIR as an argument: it may hold quotes)
  "$PYTHON" -c "
import json, sys
s = json.load(open(sys.argv[1] + '/summary.json'))
assert $2, s
" "$1"
}

base="$here/scenes/base.json"
mesh_base="$here/scenes/mesh_zfold.json"
gas="$scenes/gas_two_chamber.json"

# --- crashes: refused before the gas model, or gmsh, allocates anything
edit "$gas" gas_30000 's["gas"]["compartments"] = [{"name": "c%d" % i, "volume": 1e-3, "initial_pressure": 1e5} for i in range(30000)]; s["gas"].pop("connections"); s["gas"].pop("supply")'
refused gas gas_30000 "gas.compartments" "at most 64"
edit "$mesh_base" tube_2e307 's["mesh"]["length"] = 2e307; del s["fold"]'
refused mesh tube_2e307 "mesh.edge_length" "triangles"
refused mesh tube_2e307 "mesh.edge_length" "the mesh numbering holds" --allow-large
edit "$mesh_base" lidded_long 's["mesh"].update({"length": 2000, "closures": "lids"}); del s["fold"]'
refused mesh lidded_long "mesh.edge_length" "--allow-large"

# --- unbounded work: the estimate, the key and the flag that lifts the limit
edit "$base" disc_fine 's["mesh"].update({"radius": 1, "edge_length": 1e-5})'
refused run disc_fine "mesh.edge_length" "triangles"
refused mesh disc_fine "mesh.edge_length" "triangles"
edit "$base" disc_memory 's["mesh"].update({"radius": 1, "edge_length": 1e-4})'
refused run disc_memory "mesh.edge_length" "of memory: more than this machine's"
refused run disc_memory "mesh.edge_length" "--allow-large"
edit "$base" stiff 's["material"]["youngs_modulus"] = 1e30'
refused run stiff "time.end" "steps"
refused run stiff "time.end" "--allow-large"
edit "$base" tiny_dt 's["time"].update({"end": 1e6, "dt": 1e-9})'
refused run tiny_dt "time.end" "needs 1e+15 steps"
edit "$base" cell_factor 's["contact"] = {"thickness": 2e-4, "cell_factor": 1e-9}'
refused run cell_factor "contact.cell_factor" "no longer a key"
# a contact skin or thickness of the mesh's size: every (node, triangle) pair a candidate
edit "$base" contact_skin 's["mesh"]["edge_length"] = 0.0015; s["contact"] = {"thickness": 2e-4, "skin": 1e3}'
refused run contact_skin "contact.skin" "candidate pairs"
refused run contact_skin "contact.skin" "--allow-large"
edit "$base" contact_thickness 's["mesh"]["edge_length"] = 0.0015; s["contact"] = {"thickness": 10}'
refused run contact_thickness "contact.thickness" "candidate pairs"
edit "$gas" gas_rows 's["output"]["interval"] = 1e-300'
refused gas gas_rows "output.interval" "output rows"
edit "$gas" gas_fixed 's["integrator"].update({"name": "rk4", "fixed_step": 1e-12})'
refused gas gas_fixed "integrator.fixed_step" "--allow-large"
# --allow-large lifts the step limit: 1e10 steps at an unstable step diverge at once (exit 1).
edit "$base" lifted 's["time"].update({"end": 1e6, "dt": 1e-4, "allow_unstable_dt": True})'
refused run lifted "time.end" "--allow-large"
"$INFLATE" run "$work/lifted.json" -o "$work/out_lifted_run" --quiet --allow-large 2>"$work/lifted_run.err"
rc=$?
if [ $rc -eq 1 ] && summary_is "$work/out_lifted_run" "s['status'] == 'diverged'"; then ok; else bad "--allow-large: rc=$rc $(cat "$work/lifted_run.err")"; fi

# --- wrong verdicts
edit "$base" end_1e20 's["time"]["end"] = 1e20'
refused run end_1e20 "time.end" "2^53"
refused run end_1e20 "time.end" "2^53" --allow-large
# unloaded membranes: energies and balance error are round-off; the run finishes
edit "$base" zero_pressure 's["pressure"]["gauge"] = 0'
edit "$base" free_sphere 's["mesh"] = {"shape": "sphere", "radius": 0.1, "edge_length": 0.03}; del s["boundary"]; del s["pressure"]; s["damping"]["alpha"] = 0'
for name in zero_pressure free_sphere; do
  "$INFLATE" run "$work/$name.json" -o "$work/out_$name" --quiet 2>"$work/$name.err"
  rc=$?
  if [ $rc -eq 0 ] && summary_is "$work/out_$name" "s['complete'] is True and s['status'] == 'finished' and s['energy_balance_error_rel'] < 1e-6"; then ok;
  else bad "$name: rc=$rc $(cat "$work/$name.err")"; fi
done
# a valid nu = -0.9 for which the Hencky shooting finds no solution: the run stands, the
# comparison is marked unavailable with the reason
edit "$base" auxetic 's["material"]["poisson_ratio"] = -0.9'
"$INFLATE" run "$work/auxetic.json" -o "$work/out_auxetic" --quiet 2>"$work/auxetic.err"
rc=$?
if [ $rc -eq 0 ] && summary_is "$work/out_auxetic" "s['complete'] is True and s['status'] == 'finished' and s['hencky_centre_deflection'] is None and 'Hencky' in s['hencky_unavailable']"; then ok;
else bad "auxetic: rc=$rc $(cat "$work/auxetic.err")"; fi

# --- exit code and message
"$PYTHON" -c "
import json
t = json.dumps(json.load(open('$base')), indent=1).replace('\"radius\": 0.1', '\"radius\": 1e400')
open('$work/overflow.json', 'w').write(t)"
refused run overflow "mesh.radius" "1e400 (line 5) is beyond the range of a double"
printf '{"name": "a",\n "mesh": {"shape": "disc", "radius": 0.1, "edge_length": 0.02, "radius": 0.2}}\n' > "$work/duplicate.json"
refused run duplicate "mesh.radius" "given twice"
printf '{"name": "a", "name": "b"}\n' > "$work/duplicate_top.json"
refused mesh duplicate_top "name" "given twice"
edit "$gas" prescribed 's["gas"]["compartments"][0]["volume_mode"] = "prescribed"'
refused gas prescribed "gas.compartments[0].volume_schedule" "is required"
edit "$mesh_base" compartments 's["mesh"]["compartments"] = 1e10'
refused mesh compartments "mesh.compartments" "got 1e+10"
edit "$mesh_base" links 's["fold"]["links"] = 1e12'
refused mesh links "fold.links" "got 1e+12"
edit "$base" exclude_rings 's["contact"] = {"thickness": 2e-4, "exclude_rings": 1e12}'
refused run exclude_rings "contact.exclude_rings" "got 1e+12"
for v in -5 0; do
  edit "$gas" "max_steps_$v" "s['integrator']['max_steps'] = $v"
  refused gas "max_steps_$v" "integrator.max_steps" "got $v"
done
edit "$gas" closure_cycle 's["gas"]["compartments"][0]["closure_upstream"] = "chamber2"'
refused gas closure_cycle "gas.compartments[0].closure_upstream" "cycle"
edit "$gas" gas_65 's["gas"]["compartments"] = [{"name": "c%d" % i, "volume": 1e-3, "initial_pressure": 1e5} for i in range(65)]; s["gas"].pop("connections"); s["gas"].pop("supply")'
refused gas gas_65 "gas.compartments" "at most 64"
# a scene "file" that never ends, and a folder as the scene
"$INFLATE" run /dev/zero -o "$work/out_zero" --quiet 2>"$work/zero.err"
if [ $? -eq 2 ] && grep -q "^inflate: bad input: /dev/zero: is larger than 256 MB" "$work/zero.err" && [ ! -e "$work/out_zero" ]; then ok; else bad "/dev/zero as the scene: $(cat "$work/zero.err")"; fi
"$INFLATE" gas "$work" -o "$work/out_folder" --quiet 2>"$work/folder.err"
if [ $? -eq 2 ] && grep -q "^inflate: bad input: $work: cannot be read" "$work/folder.err"; then ok; else bad "a folder as the scene: $(cat "$work/folder.err")"; fi
# output folders: empty, under a file, where nothing can be created -> exit 2 before any work
touch "$work/a_file"
mkdir -p "$work/cwd"
for dir in "" "$work/a_file" "$work/a_file/out" "/proc/inflate_out"; do
  (cd "$work/cwd" && "$INFLATE" run "$base" -o "$dir" --quiet 2>"$work/dir.err")
  rc=$?
  if [ $rc -eq 2 ] && grep -q "^inflate: bad input: -o: " "$work/dir.err" && [ -z "$(ls -A "$work/cwd")" ] && [ ! -e "/proc/inflate_out" ]; then ok;
  else bad "-o \"$dir\": rc=$rc, cwd: $(ls -A "$work/cwd") $(cat "$work/dir.err")"; fi
done
(cd "$work/cwd" && "$INFLATE" gas "$gas" -o "" --quiet 2>"$work/dir.err")
if [ $? -eq 2 ] && [ -z "$(ls -A "$work/cwd")" ]; then ok; else bad "gas -o \"\": $(cat "$work/dir.err")"; fi

# --- outputs
# a run that blows up between two samples writes its last finite state
edit "$base" diverge 's["time"].update({"dt": 1e-4, "allow_unstable_dt": True, "end": 0.05})'
"$INFLATE" run "$work/diverge.json" -o "$work/out_diverge" --quiet 2>"$work/diverge.err"
rc=$?
if [ $rc -eq 1 ] && "$PYTHON" -c "
import json, meshio, numpy as np, xml.etree.ElementTree as ET
d = '$work/out_diverge'
s = json.load(open(d + '/summary.json'))
assert s['status'] == 'diverged' and 'non-finite' in s['message'], s
sets = list(ET.parse(d + '/series.pvd').getroot().iter('DataSet'))
assert len(sets) == s['states_written'] >= 2, len(sets)
assert float(sets[-1].attrib['timestep']) == s['last_state_time'] > 0, (sets[-1].attrib, s['last_state_time'])
u = np.asarray(meshio.read(d + '/' + sets[-1].attrib['file']).point_data['displacement'])
assert np.isfinite(u).all() and np.abs(u).max() > 0
"; then ok; else bad "diverging run, last state: rc=$rc $(cat "$work/diverge.err")"; fi
# an output interval beyond the run: the first and the last state only
edit "$base" interval_1e300 's["output"]["interval"] = 1e300'
"$INFLATE" run "$work/interval_1e300.json" -o "$work/out_interval" --quiet 2>"$work/interval.err"
if [ $? -eq 0 ] && summary_is "$work/out_interval" "s['states_written'] == 2" && [ "$(ls "$work/out_interval/states" | wc -l)" -eq 2 ]; then ok;
else bad "output.interval 1e300: $(ls "$work/out_interval/states" | wc -l) states"; fi
# a reused DIR: the earlier run's state files are removed, other files stay
edit "$base" many_states 's["output"]["interval"] = 0.001'
"$INFLATE" run "$work/many_states.json" -o "$work/out_reuse" --quiet 2>/dev/null
touch "$work/out_reuse/notes.txt"
"$INFLATE" run "$base" -o "$work/out_reuse" --quiet 2>/dev/null
if [ $? -eq 0 ] && [ -e "$work/out_reuse/notes.txt" ] && "$PYTHON" -c "
import json, os, xml.etree.ElementTree as ET
d = '$work/out_reuse'
listed = sorted(x.attrib['file'] for x in ET.parse(d + '/series.pvd').getroot().iter('DataSet'))
present = sorted('states/' + f for f in os.listdir(d + '/states'))
assert listed == present, (len(listed), len(present))
"; then ok; else bad "reused DIR keeps stale states"; fi

# --- paths with spaces and apostrophes reach the children as one argument (process/run.hpp)
odd="$work/with space/it's"
"$INFLATE" gas "$gas" -o "$odd" --integrator rk8pd --quiet 2>"$work/odd.err"
if [ $? -eq 0 ] && [ -s "$odd/pressures.png" ]; then ok; else bad "gas into \"$odd\": $(cat "$work/odd.err")"; fi
mkdir -p "$work/out"
(cd "$work" && "$INFLATE" gas "$gas" -o "out/it's" --integrator rk8pd --quiet 2>"$work/its.err")
if [ $? -eq 0 ] && [ -s "$work/out/it's/pressures.png" ]; then ok; else bad "gas -o out/it's: $(cat "$work/its.err")"; fi
"$INFLATE" run "$base" -o "$odd run" --quiet 2>"$work/odd_run.err"
if [ $? -eq 0 ] && summary_is "$odd run" "s['complete'] is True" && [ -s "$odd run/series.pvd" ]; then ok; else bad "run into \"$odd run\": $(cat "$work/odd_run.err")"; fi

echo "guards: $passed passed, $failed failed"
[ $failed -eq 0 ]
