#!/usr/bin/env bash
# The findings of the fuzzers (fuzz/README.md) as CLI regression tests: every line of
# fuzz/regressions.txt names an input of the seed corpus that once crashed, hung or ended
# without the clean message, the subcommand that reads it and the key its message must name.
# Each must now exit 2 with "inflate: bad input: FILE: KEY: problem" and leave no output folder.
#   run FILE KEY | mesh FILE KEY | gas FILE KEY: inflate SUBCOMMAND FILE -o DIR
#   msh FILE KEY: FILE is a .msh; it runs as mesh.file of the fuzz_msh target's scene
# Usage: INFLATE=path/to/inflate test_fuzz_regressions.sh WORKDIR
source "$(dirname "$0")/harness.sh"
root="$here/../.."
n=0
while read -r cmd file key _; do
  case "$cmd" in ''|'#'*) continue ;; esac
  n=$((n + 1))
  name="r$n"
  input="$root/$file"
  if [ "$cmd" = msh ]; then
    mkdir -p "$work/$name"
    cp "$input" "$work/$name/fuzz.msh"
    cat >"$work/$name/scene.json" <<'SCENE'
{"mesh": {"shape": "file", "file": "fuzz.msh"},
 "material": {"youngs_modulus": 1e6, "poisson_ratio": 0.3, "density": 1000, "thickness": 1e-3},
 "pressure": {"gauge": 100}, "time": {"end": 1e-4}}
SCENE
    input="$work/$name/scene.json"
    cmd=run
  fi
  [ "$key" = '-' ] && key=""
  quiet=--quiet
  [ "$cmd" = mesh ] && quiet=
  timeout 60 "$INFLATE" "$cmd" "$input" -o "$work/out_$name" $quiet 2>"$work/$name.err" >/dev/null
  rc=$?
  expected="inflate: bad input: $input: ${key:+$key: }"
  if [ $rc -eq 2 ] && head -1 "$work/$name.err" | grep -qF -- "$expected" && [ ! -e "$work/out_$name" ]; then ok
  else bad "$file ($cmd): rc=$rc, expected 2 and \"$expected...\": $(head -c 600 "$work/$name.err")"; fi
done <"$root/fuzz/regressions.txt"
echo "test_fuzz_regressions: $passed passed, $failed failed"
[ $failed -eq 0 ] && [ $n -gt 0 ]
