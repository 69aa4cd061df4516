#!/usr/bin/env bash
# The sanitizer build (the sanitize preset: clang, AddressSanitizer + UndefinedBehaviorSanitizer,
# libFuzzer): builds it, runs the unit and CLI tests under it, then each fuzz target for a
# fixed number of executions (scripts/fuzz.sh; first argument, default 50000). CI runs it.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize
ctest --preset sanitize
bash scripts/fuzz.sh "${1:-50000}"
