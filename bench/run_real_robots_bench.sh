#!/usr/bin/env bash
# `lightrocks verify` on the published iiwa and Panda descriptions in ../shared/robots (10 poses,
# 20 motions per cell), and collision checks/s with and without the robots' collision filters.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
if [ ! -d ../shared/robots ]; then
  echo "no ../shared/robots next to the checkout: nothing to measure" >&2
  exit 2
fi
"$build/bench/lr_bench_real_robots" .
