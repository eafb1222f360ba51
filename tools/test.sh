#!/usr/bin/env bash
# The whole test suite, as CI runs it: a sanitizer build of the frontend and analysis tests,
# 60 seconds of fuzzing shared by the fuzz targets, then the full build and every test. CTest's
# summary of the full suite is the last thing printed.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache hits across checkouts in other folders (CI clones afresh): paths relative to here.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true
# Tests write under std::filesystem::temp_directory_path(), which follows TMPDIR: a folder of
# this run's own keeps two runs on one machine (a developer's and CI's) out of each other's way.
TMPDIR=$(mktemp -d "${TMPDIR:-/tmp}/lightrocks-tests.XXXXXX")
export TMPDIR
trap 'rm -rf "$TMPDIR"' EXIT

echo "== frontend, analysis, simulation and language-server tests under AddressSanitizer and UBSan"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DLR_SANITIZE=ON -DLR_WERROR=ON
cmake --build build-asan --target lr_frontend_tests lr_analysis_tests lr_sim_tests lr_lsp_tests
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir build-asan -L '^(sanitize|sim|lsp)$' --no-tests=error --output-on-failure -j 2

echo "== fuzzing: one 60 s budget shared by every target (docs/fuzzing.md)"
# Builds all targets in build-fuzz, prints each one's inputs and exec/s, fails on a crash.
tools/fuzz.sh 60s

echo "== full build and test suite"
cmake -S . -B build -G Ninja -DLR_WERROR=ON
cmake --build build
ctest --test-dir build --no-tests=error --output-on-failure -j 2
