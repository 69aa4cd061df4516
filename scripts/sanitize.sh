#!/usr/bin/env bash
# The sanitizer build (the sanitize preset: clang, AddressSanitizer + UndefinedBehaviorSanitizer,
# libFuzzer): builds it, runs the unit and CLI tests under it, then each fuzz target for a
# fixed number of executions (scripts/fuzz.sh; first argument, default 20000). CI runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize
# The tests that run whole mills run in the release suite; here only the resume test that reads
# damaged checkpoints, whose run goes through every stage into the sampling with the fields, wear
# and frames recorded (the others are the same code at ten times the cost under the sanitizers;
# the preset does not build the test executables that hold only such runs).
skipped=(
  'Resume\.(AKilled|AnInterrupted|AFinished|ACaseStarts)' '^python\.'
  'GeometryCli\.MeshStirrerDraws' 'MillCli\.(RunWrites|PowerAddsUp|ConvertWrites)'
)
ctest --preset sanitize -E "$(IFS='|'; echo "${skipped[*]}")"
bash scripts/fuzz.sh "${1:-20000}"
