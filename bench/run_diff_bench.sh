#!/usr/bin/env bash
# Times `lightrocks diff` against a plain `lightrocks check` on the 10,000-model synthetic library
# in a git repository where one commit changed one skill; prints a table (docs/ci.md, issue 17).
# Usage: bench/run_diff_bench.sh [BUILD_DIR] [MODELS] [RUNS]   (default: build 10000 3)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
models=${2:-10000}
runs=${3:-3}
lr="$(pwd)/$build/cli/lightrocks"
gen="$(pwd)/$build/bench/lr_gen_library"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

git_() { git -C "$work/lib" -c user.name=bench -c user.email=bench@example.invalid \
  -c commit.gpgsign=false -c core.hooksPath=/dev/null "$@"; }

"$gen" "$work/lib" "$models" > /dev/null
git_ init -q
git_ add -A
git_ commit -q -m library
# One skill changed: its node `n0` renamed to `first` (declaration and transitions), which
# changes its generated code but none of its outcomes.
skill=$(cd "$work/lib" && find lib -name '*.skill' | LC_ALL=C sort | awk 'NR == 1')
sed -i 's/\bn0\b/first/g' "$work/lib/$skill"
git_ commit -q -am "change $skill"

measure() {  # prints wall s, CPU s (user + system) and peak MiB of one run, in the repository
  (cd "$work/lib" && /usr/bin/time -f "%e %U %S %M" "$@" > /dev/null 2> "$work/time") || true
  tail -1 "$work/time" | awk '{ printf "%s %.2f %.0f\n", $1, $2 + $3, $4 / 1024 }'
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / (b > 0 ? b : 0.001) }'; }

echo "## lightrocks diff vs check, $models models, one skill changed ($(nproc) cores)"
echo
echo "| run | check wall s (CPU s) | diff HEAD~1 HEAD wall s (CPU s) | ratio wall (CPU) | diff HEAD~1 . wall s (CPU s) | ratio wall (CPU) | peak MiB check / diff |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
for run in $(seq 1 "$runs"); do
  read -r check check_cpu check_mib < <(measure "$lr" check .)
  read -r diff diff_cpu diff_mib < <(measure "$lr" diff HEAD~1 HEAD)
  read -r tree tree_cpu _ < <(measure "$lr" diff HEAD~1 .)
  echo "| $run | $check ($check_cpu) | $diff ($diff_cpu) | $(ratio "$diff" "$check") ($(ratio "$diff_cpu" "$check_cpu")) |" \
       "$tree ($tree_cpu) | $(ratio "$tree" "$check") ($(ratio "$tree_cpu" "$check_cpu")) | $check_mib / $diff_mib |"
done
echo
(cd "$work/lib" && "$lr" diff HEAD~1 HEAD > "$work/diff.txt") || true
head -4 "$work/diff.txt"
