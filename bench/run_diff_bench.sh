#!/usr/bin/env bash
# Times `lightrocks diff` against a plain `lightrocks check` on the 10,000-model synthetic library
# in a git repository where one commit changed one skill, and `lightrocks diff --workcell` against
# `lightrocks verify` on the shipped models where one commit changed one process; prints two
# tables (docs/ci.md, issue 17).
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

# With `--workcell`: the shipped models in a repository where one commit edited one process
# (ScrewInLightbulb's comment); `diff HEAD~1 HEAD --workcell`, which simulates in HEAD only the
# roots the change reaches and takes the others (ScrewAssembly's) from BASE, against `verify` of
# one version, which a diff that simulated both in full would run twice. Fine collision checks and
# K = 3 make the simulation, not the start of the processes, the cost.
cell=models/cells/ScrewCell.workcell
tolerances=(--resolution-mm 0.2 --max-cycles 3)
mkdir "$work/shipped"
cp -r models "$work/shipped/models"
printf 'roots = ["models"]\nexclude = ["models/examples/faulty/**"]\n' > "$work/shipped/lightrocks.toml"
gits() { git -C "$work/shipped" -c user.name=bench -c user.email=bench@example.invalid \
  -c commit.gpgsign=false -c core.hooksPath=/dev/null "$@"; }
gits init -q
gits add -A
gits commit -q -m shipped
sed -i '1s/(iiwa user study)/(the iiwa user study)/' \
  "$work/shipped/models/assembly/lightbulb/ScrewInLightbulb.process"
gits commit -q -am "ScrewInLightbulb: comment"
measure_shipped() {
  (cd "$work/shipped" && /usr/bin/time -f "%e %U %S %M" "$@" > /dev/null 2> "$work/time") || true
  tail -1 "$work/time" | awk '{ printf "%s %.2f %.0f\n", $1, $2 + $3, $4 / 1024 }'
}
echo
echo "## lightrocks diff --workcell vs verify, shipped models, one process edited, ${tolerances[*]} ($(nproc) cores)"
echo
echo "| run | verify wall s (CPU s) | diff HEAD~1 HEAD --workcell wall s (CPU s) | ratio to 2 × verify wall (CPU) | peak MiB verify / diff |"
echo "|---:|---:|---:|---:|---:|"
for run in $(seq 1 "$runs"); do
  read -r verify verify_cpu verify_mib < <(measure_shipped "$lr" verify --workcell "$cell" "${tolerances[@]}" models)
  read -r kdiff kdiff_cpu kdiff_mib < <(measure_shipped "$lr" diff HEAD~1 HEAD --workcell "$cell" "${tolerances[@]}")
  double=$(awk -v a="$verify" 'BEGIN { print 2 * a }')
  double_cpu=$(awk -v a="$verify_cpu" 'BEGIN { print 2 * a }')
  echo "| $run | $verify ($verify_cpu) | $kdiff ($kdiff_cpu) |" \
       "$(ratio "$kdiff" "$double") ($(ratio "$kdiff_cpu" "$double_cpu")) | $verify_mib / $kdiff_mib |"
done
echo
(cd "$work/shipped" && "$lr" diff HEAD~1 HEAD --workcell "$cell" "${tolerances[@]}" > "$work/kdiff.txt") || true
head -4 "$work/kdiff.txt"
