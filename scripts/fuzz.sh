#!/usr/bin/env bash
# Runs one libFuzzer target of fuzz/ (README "Fuzzing and sanitizers").
#   scripts/fuzz.sh TARGET SECONDS [BUILD] [-- LIBFUZZER_OPTIONS...]
# TARGET: scene | gas_scene | msh. BUILD: the build folder (default build/), whose sanitized
# build (build/sanitized/fuzz/fuzz_TARGET) scripts/setup.sh makes. The seed corpus
# fuzz/corpus/TARGET (in the repository, read only) is replayed first, then the target is fuzzed
# for SECONDS with the dictionary of scene keys; new inputs go to BUILD/fuzz/corpus/TARGET (kept
# between runs), a crash, a sanitizer report, an uncaught exception, an input slower than 25 s or
# above 2 GB goes to BUILD/fuzz/artifacts/ and the script exits non-zero. CI runs 30 s per target
# (ctest fuzz_TARGET); the long run is e.g. `nice scripts/fuzz.sh scene 3600`.
# To make a finding a regression input: copy the artifact into fuzz/corpus/TARGET/ and fix.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
target="${1:?usage: fuzz.sh TARGET SECONDS [BUILD] [-- OPTIONS]}"
seconds="${2:?usage: fuzz.sh TARGET SECONDS [BUILD] [-- OPTIONS]}"
build="${3:-$here/build}"
shift $(( $# >= 3 ? 3 : $# ))
[ "${1:-}" = "--" ] && shift
fuzzer="$build/sanitized/fuzz/fuzz_$target"
[ -x "$fuzzer" ] || { echo "fuzz.sh: $fuzzer is not built (bash scripts/setup.sh)" >&2; exit 2; }
seeds="$here/fuzz/corpus/$target"
[ -d "$seeds" ] || { echo "fuzz.sh: no seed corpus $seeds" >&2; exit 2; }
work="$build/fuzz/corpus/$target"
artifacts="$build/fuzz/artifacts/$target/"
mkdir -p "$work" "$artifacts"
max_len=65536
dict=(-dict="$here/fuzz/scene.dict")
[ "$target" = msh ] && dict=(-dict="$here/fuzz/msh.dict")
# No leak check per input: gmsh leaks a few bytes per session (tests/sanitizers/lsan.supp), and
# libFuzzer would then scan the heap after every input (10x slower). The sanitized unit and CLI
# tests check leaks.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=0}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$here/tests/sanitizers/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
# The work folder first: libFuzzer writes new inputs into the first corpus folder only.
exec "$fuzzer" "$work" "$seeds" "${dict[@]}" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 \
  -malloc_limit_mb=2048 -max_len=$max_len -artifact_prefix="$artifacts" -print_final_stats=1 "$@"
