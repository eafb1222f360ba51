#!/usr/bin/env bash
# First steps on a fresh Debian machine: install the packages, build, check the shipped models
# and verify the case studies in their workcells.
set -euo pipefail
cd "$(dirname "$0")/.."
sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
$sudo apt-get update
$sudo apt-get install -y $(cat tools/debian-packages.txt)
cmake -S . -B build -G Ninja
cmake --build build
build/cli/lightrocks check models/
# The LBR case studies, simulated on every path in their workcells.
for study in ScrewCell:screwing StackCell:stacking SocketCell:sockets LightbulbCell:lightbulb ConveyorCell:conveyor; do
  build/cli/lightrocks verify --workcell "models/cells/${study%%:*}.workcell" "models/assembly/${study#*:}"
done
