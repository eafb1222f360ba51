#!/usr/bin/env bash
# Packaging of the VS Code extension, as a fresh checkout does it: editors/vscode is copied
# into a temporary folder (without node_modules and dist), `npm ci` installs from its
# package-lock.json, scripts/package.sh builds lightrocks-<version>.vsix into another
# temporary folder, and vsix_check.js looks inside the package.
#
#   tests/editors/package_test.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
lr_require_node
lr_require_tool npm "npm, the package manager of Node.js"
lr_require_tool tar "tar"

work=$(mktemp -d "${TMPDIR:-/tmp}/lightrocks-package-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/vscode" "$work/out"
tar -C "$LR_EXTENSION_DIR" --exclude=./node_modules --exclude=./dist --exclude='*.vsix' -cf - . | tar -C "$work/vscode" -xf -

echo "== npm ci in a copy of editors/vscode"
(cd "$work/vscode" && npm ci --no-audit --no-fund --ignore-scripts) || { echo "FAIL: npm ci"; exit 1; }

echo "== scripts/package.sh"
"$work/vscode/scripts/package.sh" "$work/out" >"$work/package.log" 2>&1 || {
  cat "$work/package.log"
  echo "FAIL: scripts/package.sh"
  exit 1
}
grep -E 'WARNING|ERROR|DONE' "$work/package.log" || true
version=$(node -p "require('$LR_EXTENSION_DIR/package.json').version")
vsix="$work/out/lightrocks-$version.vsix"
[ -f "$vsix" ] || { ls -l "$work/out"; echo "FAIL: $vsix was not made"; exit 1; }

echo "== the package"
node "$LR_EDITORS_TESTS/vsix_check.js" "$vsix" "$work/unpacked"
