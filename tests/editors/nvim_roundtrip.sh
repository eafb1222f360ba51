#!/usr/bin/env bash
# The Neovim round trip through the real language server (nvim_roundtrip.lua): a copy of the
# shipped models and lightrocks.toml in a temporary folder, LR_MODEL opened in headless Neovim
# with the client of editors/nvim/lightrocks.lua, a wrong unit typed, its quick fix applied.
#
#   tests/editors/nvim_roundtrip.sh LIGHTROCKS_EXECUTABLE
#
# LR_MODEL (default models/assembly/screwing/Screwing.skill; a relative path names a file of
# the copy), LR_FIND, LR_REPLACE, LR_CODE and LR_TIMEOUT_MS are passed on to nvim_roundtrip.lua.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
server=${1:-${LIGHTROCKS:-}}
if [ -z "$server" ]; then
  echo "usage: $0 LIGHTROCKS_EXECUTABLE"
  exit 2
fi
lr_require_tool nvim "Neovim 0.7 or newer, the Debian package neovim"
version=$(nvim --version | sed -n '1s/^NVIM v\([0-9]*\)\.\([0-9]*\).*/\1 \2/p')
read -r major minor <<<"${version:-0 0}"
if [ "$major" -eq 0 ] && [ "$minor" -lt 7 ]; then
  lr_missing_tool "nvim $(nvim --version | head -1) is older than 0.7"
fi
if [ ! -x "$server" ]; then
  echo "FAIL: the server $server is not an executable file"
  exit 1
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/lightrocks-nvim-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
cp -R "$LR_SOURCE_DIR/models" "$work/models"
cp "$LR_SOURCE_DIR/lightrocks.toml" "$work/lightrocks.toml"
mkdir -p "$work/xdg/config" "$work/xdg/data" "$work/xdg/state" "$work/xdg/cache"

LIGHTROCKS="$(cd "$(dirname "$server")" && pwd)/$(basename "$server")"
export LIGHTROCKS
LR_MODEL=${LR_MODEL:-models/assembly/screwing/Screwing.skill}
case "$LR_MODEL" in
  /*) ;;
  *) LR_MODEL="$work/$LR_MODEL" ;; # a model of the copy
esac
export LR_MODEL
export LR_FIND=${LR_FIND:-= 2 Nm;}
export LR_REPLACE=${LR_REPLACE:-= 2 Nmm;}
export LR_CODE=${LR_CODE:-LR004}
export LR_TIMEOUT_MS=${LR_TIMEOUT_MS:-10000}
# No user configuration, plugins, shada or swap files; the LSP log goes into the folder.
export XDG_CONFIG_HOME="$work/xdg/config" XDG_DATA_HOME="$work/xdg/data" \
  XDG_STATE_HOME="$work/xdg/state" XDG_CACHE_HOME="$work/xdg/cache"

status=0
(cd "$work" && timeout 300 nvim --headless -u NONE -i NONE -n \
  -c "luafile $LR_EDITORS_TESTS/nvim_roundtrip.lua" </dev/null) || status=$?
if [ "$status" -eq 124 ]; then
  echo "FAIL: nvim did not finish within 300 s"
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "FAIL: nvim_roundtrip.lua failed (exit code $status)"
  exit 1
fi
