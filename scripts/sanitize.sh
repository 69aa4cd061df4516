#!/usr/bin/env bash
# The sanitizer build (the sanitize preset: clang, AddressSanitizer + UndefinedBehaviorSanitizer,
# libFuzzer): builds it, runs the unit and CLI tests under it, then each fuzz target for a
# fixed number of executions (scripts/fuzz.sh; first argument, default 50000). CI runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize
# The tests that run whole mills run in the release suite; here one of each kind (a run
# directory; a run with the fields and the wear recorded; the resume test that reads damaged
# checkpoints): the others are the same code at ten times the cost under the sanitizers.
skipped=(
  'Resume\.(AKilled|AnInterrupted|AFinished|ACaseStarts)' 'ResumeOnTwoThreads'
  'Sweep\.(ThreePoints|Zipped)' 'Calibrate\.Recovers' '^python\.'
  'Report\.(OneRun|RunsSide|ASweep|AsABrowser)' 'GeometryCli\.MeshStirrerDraws'
  'MillCli\.(PowerAddsUp|ConvertWrites)' 'WearCli\.(Predicting|BadWearInput)'
)
ctest --preset sanitize -E "$(IFS='|'; echo "${skipped[*]}")"
bash scripts/fuzz.sh "${1:-50000}"
