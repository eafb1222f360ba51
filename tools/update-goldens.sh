#!/usr/bin/env bash
# Rewrites tests/golden/cases/*/expected.txt from what the toolkit prints now, then shows what
# changed: review every hunk before committing (a golden that was regenerated unread tests
# nothing). Usage: tools/update-goldens.sh [BUILD_DIR] (default: build).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cmake --build "$build" --target lr_analysis_tests
LR_UPDATE_GOLDEN=1 "$build/tests/lr_analysis_tests" --gtest_filter='Cases/GoldenTest.FindingsMatchExpected/*' \
  --gtest_brief=1 > /dev/null
git --no-pager diff --stat -- tests/golden/cases
git status --short -- tests/golden/cases | grep "^??" || true  # new cases
