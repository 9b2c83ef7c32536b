#!/usr/bin/env bash
# Short cases for the sanitized inflate (ctest asan_cli_short; cmake/sanitizers.cmake): a short
# clamped-disc run with contact and DXF output, a run that diverges (last state kept), a gas run,
# the meshes of a Z-folded tube, and bad input of each reader. Every sanitizer report is fatal
# (halt_on_error), so a report fails its case. The whole of tests/cli/test_guards.sh under the
# sanitizers takes ~5 min on this machine, beyond the CI budget; tests/cli/test_guards.sh runs
# with the Release inflate (ctest cli_guards).
# Usage: INFLATE=path/to/sanitized/inflate PYTHON=python3 test_sanitized_runs.sh WORKDIR
source "$(dirname "$0")/harness.sh"
scenes="$here/../../scenes"
edit() { "$PYTHON" "$here/make_bad_scene.py" "$1" "$work/$2.json" "$3"; }
expect() {  # expect RC SUBCOMMAND NAME [ARGS...]
  local want="$1" cmd="$2" name="$3"
  shift 3
  "$INFLATE" "$cmd" "$work/$name.json" -o "$work/out_$name" "$@" >/dev/null 2>"$work/$name.err"
  local rc=$?
  if [ $rc -eq "$want" ] && ! grep -q "Sanitizer" "$work/$name.err"; then ok; else bad "$name: rc=$rc (expected $want): $(head -c 2000 "$work/$name.err")"; fi
}
base="$here/scenes/base.json"
edit "$base" disc 's["time"]["end"] = 0.005; s["contact"] = {"thickness": 2e-4}; s["output"] = {"interval": 0.001, "dxf": True}'
expect 0 run disc --quiet
edit "$base" diverge 's["time"].update({"end": 0.01, "dt": 1e-4, "allow_unstable_dt": True})'
expect 1 run diverge --quiet
edit "$scenes/gas_two_chamber.json" gas 's["time"]["end"] = 0.2'
expect 0 gas gas --quiet --integrator rk4
edit "$here/scenes/mesh_zfold.json" mesh 'pass'
expect 0 mesh mesh
edit "$base" bad_run 's["mesh"]["radius"] = -1'
expect 2 run bad_run --quiet
edit "$scenes/gas_two_chamber.json" bad_gas 's["gas"]["compartments"][0]["closure_upstream"] = "chamber2"'
expect 2 gas bad_gas --quiet
edit "$here/scenes/mesh_zfold.json" bad_mesh 's["fold"]["fold_angles_deg"] = [200]'
expect 2 mesh bad_mesh
echo "test_sanitized_runs: $passed passed, $failed failed"
[ $failed -eq 0 ]
