#!/usr/bin/env bash
# The TextMate grammars on every shipped model (grammar_test.js). Needs node and npm: the
# devDependencies vscode-textmate and vscode-oniguruma of editors/vscode are installed with
# `npm ci` into WORK_DIR (default: $TMPDIR/lightrocks-editors-npm), once per lock file.
#
#   tests/editors/grammar_test.sh [WORK_DIR]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
lr_require_node
lr_require_tool npm "npm, the package manager of Node.js"
work=${1:-${TMPDIR:-/tmp}/lightrocks-editors-npm}
modules=$(lr_npm_modules "$work")
LR_NODE_MODULES="$modules" exec node "$LR_EDITORS_TESTS/grammar_test.js"
