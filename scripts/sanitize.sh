#!/usr/bin/env bash
# The sanitizer build (the sanitize preset: clang, AddressSanitizer + UndefinedBehaviorSanitizer,
# libFuzzer): builds it, runs the unit and CLI tests under it, then each fuzz target for a
# fixed number of executions (scripts/fuzz.sh; first argument, default 50000). CI runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize
# (The end-to-end resume runs, 2 minutes each under the sanitizers, the Python reader's runs
# the report's but one (each makes its own two runs, 3 minutes) and the mesh stirrer's power
# against the pins' (two runs) run in the release suite; here only the resume test that reads
# damaged checkpoints.)
ctest --preset sanitize \
  -E 'Resume\.(AKilled|AnInterrupted|AFinished|ACaseStarts)|Threads/Resume|Sweep\.(ThreePoints|Zipped)|Calibrate\.Recovers|^python\.|Report\.(RunsSide|ASweep|AsABrowser)|GeometryCli\.MeshStirrerDraws'
bash scripts/fuzz.sh "${1:-50000}"
