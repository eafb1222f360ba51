#!/usr/bin/env bash
# First steps on a fresh Debian machine: install the packages, build, check the shipped models.
set -euo pipefail
cd "$(dirname "$0")/.."
sudo=""
if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
$sudo apt-get update
$sudo apt-get install -y $(cat tools/debian-packages.txt)
cmake -S . -B build -G Ninja
cmake --build build
build/cli/lightrocks check models/
