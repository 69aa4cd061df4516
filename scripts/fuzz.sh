#!/usr/bin/env bash
# Runs each libFuzzer target of the sanitize build (clang, ASan + UBSan; built by
# scripts/sanitize.sh, or here) for a fixed number of executions (first argument, default 20000)
# from its seeds: the examples' files of its kind. A crash, a sanitizer report or an exception other than the contract's
# InputError fails the run; the input is kept in tests/data/fuzz/<target>/, where
# tests/unit/fuzz_regression_test.cpp replays it in every test run from then on.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-20000}"
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize --target fuzz_case_file fuzz_legacy_input fuzz_mill_log \
  fuzz_sieve_table fuzz_wear_table

declare -A seeds=(
  [case_file]="examples/*/case.toml examples/07_legacy_input/StirrExp1.toml"
  [legacy_input]="examples/07_legacy_input/StirrExp1.dat"
  [mill_log]="examples/09_lab_data/mill_log_*.tsv"
  [sieve_table]="examples/09_lab_data/sieve_*.tsv"
  [wear_table]="examples/09_lab_data/bead_wear_*.tsv"
)
status=0
for entry in case_file legacy_input mill_log sieve_table wear_table; do
  corpus="build/sanitize/corpus/$entry"
  crashes="build/sanitize/crashes/$entry"
  mkdir -p "$corpus" "$crashes"
  # (the seeds are globs; each copied under its path, since several are case.toml)
  for seed in ${seeds[$entry]}; do cp "$seed" "$corpus/${seed//\//_}"; done
  if ! "build/sanitize/fuzz/fuzz_$entry" -runs="$runs" -max_len=65536 -timeout=20 \
      -rss_limit_mb=2048 -artifact_prefix="$crashes/" -print_final_stats=1 "$corpus" \
      > "build/sanitize/$entry.log" 2>&1; then
    status=1
    mkdir -p "tests/data/fuzz/$entry"
    cp "$crashes"/* "tests/data/fuzz/$entry/" 2>/dev/null || true
    echo "fuzz: $entry failed; its input is in tests/data/fuzz/$entry/ (build/sanitize/$entry.log):"
    grep -m 3 -E "ERROR|SUMMARY|terminate|what\(\)" "build/sanitize/$entry.log" || tail -5 "build/sanitize/$entry.log"
  else
    echo "fuzz: $entry: $(grep -m1 -oE 'stat::number_of_executed_units: *[0-9]+' "build/sanitize/$entry.log" | grep -oE '[0-9]+$') executions, no failure"
  fi
done
exit $status
