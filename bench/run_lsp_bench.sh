#!/usr/bin/env bash
# `lightrocks lsp` on the 10,000-model synthetic library (bench/bench_lsp.cc); prints a table.
# Usage: bench/run_lsp_bench.sh [BUILD_DIR] [MODELS] [EDITS]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
models=${2:-10000}
edits=${3:-100}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/bench/lr_gen_library" "$work/lib" "$models" > /dev/null
"$build/bench/lr_bench_lsp" "$(pwd)/$build/cli/lightrocks" "$work/lib" "$edits"
