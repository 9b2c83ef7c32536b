#!/usr/bin/env bash
# End-to-end runs of `inflate` on the fuzzers' scene corpus (issue #16 item 3): every input of
# fuzz/corpus/scene and BUILD/fuzz/corpus/scene (what the long fuzz runs kept) that is a JSON
# object gets a tiny time.end (1e-4 s), is written beside mesh.msh (a small disc, for
# mesh.shape "file") and run by `inflate run` (and `inflate mesh`) with a 60 s timeout. Exit 0, 1
# (a run that failed: diverged, I/O) and 2 with "inflate: bad input: FILE: ..." are outcomes; a
# signal, a timeout, exit 2 without the message or any other code is a finding (listed, and the
# script exits 1).
#   scripts/fuzz_cli.sh [BUILD] [MAX_INPUTS]
set -uo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
max="${2:-100000}"
inflate="$build/apps/inflate"
work="$build/fuzz/cli"
rm -rf "$work" && mkdir -p "$work"
"$inflate" mesh "$here/scenes/hencky_disc.json" -o "$work/disc" >/dev/null 2>&1 || true
python3 - "$work" "$max" "$here/fuzz/corpus/scene" "$build/fuzz/corpus/scene" <<'PY'
import json, pathlib, shutil, sys
work, n = pathlib.Path(sys.argv[1]), int(sys.argv[2])
inputs = sorted(p for d in sys.argv[3:] if pathlib.Path(d).is_dir() for p in pathlib.Path(d).iterdir())
k = 0
for p in inputs:
    try:
        s = json.loads(p.read_bytes())
    except Exception:
        continue
    if not isinstance(s, dict):
        continue
    t = s.get("time")
    if isinstance(t, dict):
        t["end"] = 1e-4
    d = work / f"s{k}"
    d.mkdir()
    (d / "scene.json").write_text(json.dumps(s))
    k += 1
    if k >= n:
        break
print(k, "scenes")
PY
runs=0 findings=0
for d in "$work"/s*/; do
  [ -f "$work/disc/reference.msh" ] && cp "$work/disc/reference.msh" "$d/mesh.msh"
  for cmd in run mesh; do
    runs=$((runs + 1))
    timeout 60 "$inflate" $cmd "${d}scene.json" -o "$d/out_$cmd" $([ $cmd = run ] && echo --quiet) >/dev/null 2>"$d/$cmd.err"
    rc=$?
    case $rc in
      0|1) ;;
      2) head -1 "$d/$cmd.err" | grep -qF "inflate: bad input: ${d}scene.json: " || { findings=$((findings + 1)); echo "FINDING $d ($cmd): exit 2 without the message: $(head -c 300 "$d/$cmd.err")"; } ;;
      *) findings=$((findings + 1)); echo "FINDING $d ($cmd): exit $rc: $(head -c 300 "$d/$cmd.err")" ;;
    esac
    rm -rf "$d/out_$cmd"
  done
done
echo "fuzz_cli: $runs invocations, $findings findings"
[ $findings -eq 0 ]
