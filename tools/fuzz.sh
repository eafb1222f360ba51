#!/usr/bin/env bash
# Runs the libFuzzer targets of tests/fuzz/ (docs/fuzzing.md) for a total time split evenly
# across them, one after the other on one worker each:
#
#   tools/fuzz.sh HOURS [TARGET...]     # HOURS: hours (0.5), or with a unit: 90s, 10m, 2h
#
# Builds what it runs in build-fuzz (clang, ASan + UBSan), keeps each target's corpus in
# build-fuzz/corpus/TARGET (seeded by tools/fuzz_corpus.py, growing from run to run), and puts
# crashes, hangs and running out of memory in build-fuzz/crashes/TARGET. Prints a table of the
# inputs run per target, their rate and what was found, adds one line per target to
# build-fuzz/fuzz-history.tsv, and exits 1 when a target failed (CI stops there).
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=true

usage() {
  echo "usage: tools/fuzz.sh HOURS [TARGET...]   (HOURS: 0.5, or 90s, 10m, 2h)" >&2
  exit 2
}
[ $# -ge 1 ] || usage
budget=$(awk -v t="$1" 'BEGIN {
  if (t ~ /^[0-9]*\.?[0-9]+s$/) print t + 0; else if (t ~ /^[0-9]*\.?[0-9]+m$/) print t * 60;
  else if (t ~ /^[0-9]*\.?[0-9]+h?$/) print t * 3600; else print "" }')
[ -n "$budget" ] || usage
shift

build=build-fuzz
mkdir -p "$build"
CXX=clang++ cmake -S . -B "$build" -G Ninja -DLR_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all" \
  > "$build/configure.log" || { cat "$build/configure.log"; exit 1; }
mapfile -t all < "$build/fuzz-targets.txt"
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
for target in "${targets[@]}"; do
  printf '%s\n' "${all[@]}" | grep -qx "$target" || {
    echo "tools/fuzz.sh: no target \`$target\` (targets: ${all[*]})" >&2
    exit 2
  }
done
cmake --build "$build" --target $(printf 'lr_fuzz_%s ' "${targets[@]}")
python3 tools/fuzz_corpus.py "$build/corpus" "${targets[@]}" > /dev/null

# Fast allocation for fuzzing: no allocation stacks, a small quarantine, no fill of new blocks.
# A crash found this way is run again with the default options for its full report.
export ASAN_OPTIONS="${ASAN_OPTIONS:-malloc_context_size=0:quarantine_size_mb=16:max_malloc_fill_size=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
seconds=$(awk -v b="$budget" -v n=${#targets[@]} 'BEGIN { s = int(b / n); print (s < 1 ? 1 : s) }')
dictionary() {
  case $1 in skill | task | process) echo tests/fuzz/net.dict ;; *) echo "tests/fuzz/$1.dict" ;; esac
}
# Sets `children_cpu` to the user + system seconds of this shell's finished children. Not to be
# called in a subshell ($(...)), whose `times` knows nothing of them.
children_cpu() {
  times > "$build/.times"
  children_cpu=$(awk 'NR == 2 { split($0, f, /[ms]+/); print f[1] * 60 + f[2] + f[3] * 60 + f[4] }' \
    "$build/.times")
}
stat_of() { sed -n "s/^stat::$1: *//p" "$2" | tail -1; }

echo "== fuzzing ${targets[*]}: ${seconds} s each (${budget} s in all), one worker each"
failed=0
rows=()
date=$(date +%F)
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  crashes="$build/crashes/$target"
  log="$build/fuzz-$target.log"
  mkdir -p "$corpus" "$crashes"
  children_cpu
  before=$children_cpu
  status=0
  "$build/tests/lr_fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -dict="$(dictionary "$target")" -artifact_prefix="$crashes/" -print_final_stats=1 \
    "$corpus" > "$log" 2>&1 || status=$?
  children_cpu
  cpu=$(awk -v a="$before" -v b="$children_cpu" 'BEGIN { print b - a }')
  runs=$(stat_of number_of_executed_units "$log")
  rate=$(stat_of average_exec_per_sec "$log")
  per_cpu=$(awk -v r="${runs:-0}" -v c="$cpu" 'BEGIN { print (c > 0 ? int(r / c) : 0) }')
  result=ok
  if [ "$status" -ne 0 ]; then
    failed=1
    artifact=$(sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | tail -1)
    result="FAILED (exit $status)${artifact:+: $artifact}"
    echo "-- lr_fuzz_$target failed; its log: $log"
    grep -m 20 -E 'ERROR|SUMMARY|invariant|#[0-9]+ 0x.* in lr::' "$log" || tail -20 "$log"
    if [ -n "$artifact" ]; then
      echo "-- the input again, with the full sanitizer report ($crashes/report.txt):"
      ASAN_OPTIONS= "$build/tests/lr_fuzz_$target" "$artifact" > "$crashes/report.txt" 2>&1 || true
      grep -m 30 -E 'ERROR|SUMMARY|invariant|#[0-9]+ 0x' "$crashes/report.txt" || true
    fi
  fi
  rows+=("$(printf '%-14s %6s %12s %8s %10s %8s %8s  %s' "$target" "$seconds" "${runs:-?}" \
    "${rate:-?}" "$per_cpu" "$(stat_of new_units_added "$log")" "$(ls "$corpus" | wc -l)" "$result")")
  printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$date" "$target" "$seconds" "${runs:-0}" "${rate:-0}" \
    "$per_cpu" "$result" >> "$build/fuzz-history.tsv"
done

echo
printf '%-14s %6s %12s %8s %10s %8s %8s  %s\n' target seconds inputs 'exec/s' 'exec/cpu-s' \
  new corpus result
printf '%s\n' "${rows[@]}"
echo "(exec/s: libFuzzer's, over wall time; exec/cpu-s: inputs per second of the target's own CPU"
echo " time, what it runs at on a core of its own. Inputs per target over all runs:"
echo " build-fuzz/fuzz-history.tsv.)"
exit "$failed"
