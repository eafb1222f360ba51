#!/usr/bin/env bash
# The probabilistic analysis on generated nets of 2,000 to 100,000 nodes, and a chain of
# 1,000,000 nodes made of ten 100,000-node chains in series (issue 6).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${TMPDIR:-/tmp}/lr-probability-bench
mkdir -p "$out"
dirs=()
for n in 2000 10000 100000; do
  build/bench/lr_gen_library "$out/net$n" 400 --net-size "$n" > /dev/null
  dirs+=("$out/net$n")
done
build/bench/lr_bench_probability "${dirs[@]}"
