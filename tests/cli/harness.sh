# The shared start of the CLI test scripts (sourced): strict variables, a fresh work folder from
# the first argument, and the pass/fail counters with ok / bad.
set -u
here="$(cd "$(dirname "${BASH_SOURCE[1]}")" && pwd)"
work="$1"
rm -rf "$work" && mkdir -p "$work"
passed=0
failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*"; }
