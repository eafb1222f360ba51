#!/usr/bin/env bash
# `lightrocks report` (issue 8): the report of the whole shipped library, of the screwing case
# study with its workcell (verify, simulate, replay), and of a generated 1,000-node net; time to
# write, size, and, when Chromium is installed, how long a headless Chromium takes to load the
# page and run its script (a proxy for "stays responsive": the layout is in the file already).
# Prints a table; no assertions. Run after a build: bench/run_report_bench.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
lr="$build/cli/lightrocks"
out=${TMPDIR:-/tmp}/lr-report-bench
rm -rf "$out"
mkdir -p "$out"
"$build/bench/lr_gen_library" "$out/net1000" 400 --net-size 1000 > /dev/null

now() { date +%s.%N; }
chromium=$(command -v chromium || command -v chromium-browser || true)

printf '| report | write (s) | size (MB) | nets | headless load (s) |\n|---|---|---|---|---|\n'
run() {
  local name=$1 html=$2
  shift 2
  local t0 t1 load="—"
  t0=$(now)
  summary=$("$lr" report "$@" -o "$html" || true)  # a failing gate still writes the page
  t1=$(now)
  if [ -n "$chromium" ]; then
    local l0 l1
    l0=$(now)
    timeout 120 "$chromium" --headless --no-sandbox --disable-gpu --disable-background-networking \
      --no-first-run --user-data-dir="$out/profile-$name" --dump-dom "file://$html" > /dev/null 2>&1
    l1=$(now)
    load=$(echo "$l1 - $l0" | bc)
  fi
  local nets
  nets=$(echo "$summary" | sed -n 's/.*: \([0-9]*\) nets.*/\1/p')
  [ "$load" != "—" ] && load=$(printf '%.2f' "$load")
  printf '| %s | %.2f | %.2f | %s | %s |\n' "$name" "$(echo "$t1 - $t0" | bc)" \
    "$(echo "scale=3; $(stat -c %s "$html") / 1048576" | bc)" "$nets" "$load"
}
run "shipped library (models/, no workcell)" "$out/library.html" models
for study in screwing:ScrewCell lightbulb:LightbulbCell sockets:SocketCell stacking:StackCell; do
  package=${study%%:*} cell=${study##*:}
  run "$package + $cell (verify, simulate, replay)" "$out/$package.html" \
    --workcell "models/cells/$cell.workcell" -I models "models/assembly/$package" \
    "models/cells/$cell.workcell"
done
run "generated net, 1,000 nodes" "$out/net1000.html" "$out/net1000"
echo
echo "headless load: a fresh Chromium started, the page parsed and its script run (startup included)"
