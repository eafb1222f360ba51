#!/usr/bin/env bash
# The real server's answers to the VS Code client's requests (client_contract_test.js), on a
# copy of the shipped models in a temporary folder. vscode-jsonrpc comes from the packages of
# editors/vscode/package-lock.json, installed into WORK_DIR as for grammar_test.sh.
#
#   tests/editors/client_contract_test.sh LIGHTROCKS_EXECUTABLE [WORK_DIR]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
server=${1:-${LIGHTROCKS:-}}
if [ -z "$server" ]; then
  echo "usage: $0 LIGHTROCKS_EXECUTABLE [WORK_DIR]"
  exit 2
fi
lr_require_node
lr_require_tool npm "npm, the package manager of Node.js"
if [ ! -x "$server" ]; then
  echo "FAIL: the server $server is not an executable file"
  exit 1
fi
modules=$(lr_npm_modules "${2:-${TMPDIR:-/tmp}/lightrocks-editors-npm}")
copy=$(mktemp -d "${TMPDIR:-/tmp}/lightrocks-contract-test.XXXXXX")
trap 'rm -rf "$copy"' EXIT
cp -R "$LR_SOURCE_DIR/models" "$copy/models"
cp "$LR_SOURCE_DIR/lightrocks.toml" "$copy/lightrocks.toml"
LIGHTROCKS="$(cd "$(dirname "$server")" && pwd)/$(basename "$server")" LR_NODE_MODULES="$modules" \
  node "$LR_EDITORS_TESTS/client_contract_test.js" "$copy"
