# Sourced by the editor tests (tests/editors/*.sh). Exit code 77 means "skipped" to CTest
# (SKIP_RETURN_CODE 77).
#
# A missing tool (node, npm, nvim) skips the test on a developer's machine; under CI
# (`CI=true`) it fails, so that the test cannot silently stop running (as tests/missing_tool.h
# does for the C++ tests). `LR_ALLOW_MISSING_TOOLS=1` turns that failure back into a skip.

LR_EDITORS_TESTS=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
LR_SOURCE_DIR=$(cd "$LR_EDITORS_TESTS/../.." && pwd)
LR_EXTENSION_DIR="$LR_SOURCE_DIR/editors/vscode"

lr_missing_tool() {
  if [ "${CI:-}" = true ] && [ "${LR_ALLOW_MISSING_TOOLS:-}" != 1 ]; then
    echo "FAIL: $* (CI=true: a missing tool fails the test; LR_ALLOW_MISSING_TOOLS=1 skips instead)"
    exit 1
  fi
  echo "SKIP: $*"
  exit 77
}

# lr_require_tool NAME WHAT-TO-INSTALL
lr_require_tool() {
  command -v "$1" >/dev/null 2>&1 || lr_missing_tool "$1 is not on PATH ($2)"
}

lr_require_node() {
  lr_require_tool node "Node.js 18 or newer, e.g. the Debian package nodejs"
  local major
  major=$(node -p 'process.versions.node.split(".")[0]' 2>/dev/null || echo 0)
  if [ "$major" -lt 18 ]; then
    lr_missing_tool "node $(node --version 2>/dev/null) is too old (the tests need Node.js 18 or newer)"
  fi
}

# lr_npm_modules WORK_DIR: installs the packages of editors/vscode/package-lock.json (with the
# devDependencies) into WORK_DIR/node_modules with `npm ci`, once per version of the lock
# file, and prints the node_modules folder. The source tree is not written to. Tests that run
# at the same time wait for each other (flock).
lr_npm_modules() {
  local work=$1
  mkdir -p "$work"
  local stamp lock_hash
  lock_hash=$(sha256sum "$LR_EXTENSION_DIR/package-lock.json" "$LR_EXTENSION_DIR/package.json" | sha256sum | cut -d' ' -f1)
  stamp="$work/node_modules/.lightrocks-lock-hash"
  (
    if command -v flock >/dev/null 2>&1; then flock -w 900 9 || { echo "FAIL: timed out waiting for $work/.lock" >&2; exit 1; }; fi
    if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$lock_hash" ]; then exit 0; fi
    echo "npm ci in $work (the packages of editors/vscode/package-lock.json)" >&2
    cp "$LR_EXTENSION_DIR/package.json" "$LR_EXTENSION_DIR/package-lock.json" "$work/"
    rm -rf "$work/node_modules"
    (cd "$work" && npm ci --no-audit --no-fund --ignore-scripts >&2) || { echo "FAIL: npm ci in $work" >&2; exit 1; }
    echo "$lock_hash" >"$stamp"
  ) 9>"$work/.lock" || return 1
  echo "$work/node_modules"
}
