#!/usr/bin/env bash
# Runs one of the editor tests that need Node.js alone (no npm packages):
#
#   tests/editors/node_test.sh manifest_test.js
#   tests/editors/node_test.sh client_test.js
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
[ $# -ge 1 ] || { echo "usage: $0 TEST.js"; exit 2; }
lr_require_node
exec node "$LR_EDITORS_TESTS/$1"
