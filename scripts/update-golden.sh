#!/usr/bin/env bash
# Rewrites the regression tier's golden values (tests/regression/golden/) from the current
# build: for a change that moves results on purpose. Review `git diff tests/regression` after.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build --preset release --target regression_test
STIRDEM_UPDATE_GOLDEN=1 ctest --preset release -R '^SmallCases/Regression' --output-on-failure
git --no-pager diff --stat -- tests/regression/golden || true
