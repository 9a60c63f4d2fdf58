#!/usr/bin/env bash
# Line coverage of src/ by the sanitizer set against the whole suite (issue 40): ./run test runs
# the whole suite on Release but only the sanitizer set (every test except those
# tests/sanitizer-skip.txt lists) under ASan + UBSan. This shows what the sanitizers still
# execute: both figures come from one gcov-instrumented build (preset "coverage", -O0), first
# the sanitizer set alone, then the skipped tests added to the same counters.
#   tools/coverage.sh            prints both figures and the src/ files only the skipped tests reach
# Needs gcovr (Debian's, in ./run's package list). Takes about as long as the Release suite twice.
set -euo pipefail
cd "$(dirname "$0")/.."
source <(sed -n '/^skip_names() /p; /^skip_regex() {/,/^}/p' run)  # the same selection ./run test makes

cmake --preset coverage >/dev/null
cmake --build --preset coverage
dir=build/coverage
find "$dir" -name '*.gcda' -delete
summary() {  # $1 = label: percent of src/ lines executed, and the JSON for the file list
  gcovr --gcov-ignore-parse-errors -r . --filter 'src/' --exclude 'src/third_party/' -j 2 --json-summary "$dir/coverage-$1.json" "$dir" >/dev/null
  /usr/bin/python3 -c "import json,sys; j=json.load(open('$dir/coverage-$1.json')); print(f\"$1: {j['line_percent']:.1f}% of {j['line_total']} lines of src/\")"
}
ctest --test-dir "$dir" -j2 -E "$(skip_regex)" >"$dir/ctest-set.log" 2>&1 || echo "some tests failed in the set: see $dir/ctest-set.log"
summary sanitizer-set
ctest --test-dir "$dir" -j2 -R "$(skip_regex)" >"$dir/ctest-skipped.log" 2>&1 || echo "some skipped tests failed: see $dir/ctest-skipped.log"
summary whole-suite
/usr/bin/python3 - "$dir" <<'EOF'
import json, sys
d = sys.argv[1]
files = lambda k: {f["filename"]: f["line_covered"] for f in json.load(open(f"{d}/coverage-{k}.json"))["files"]}
s, w = files("sanitizer-set"), files("whole-suite")
only = [f for f, n in w.items() if n > 0 and s.get(f, 0) == 0]
print("src/ files only the skipped tests execute:", ", ".join(only) if only else "none")
gaps = sorted(((n - s.get(f, 0), f) for f, n in w.items()), reverse=True)[:10]
print("most lines only the skipped tests execute:", ", ".join(f"{f} {n}" for n, f in gaps if n > 0))
EOF
