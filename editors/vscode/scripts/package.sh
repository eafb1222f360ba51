#!/bin/sh
# Builds lightrocks-<version>.vsix, the installable VS Code extension, with @vscode/vsce (a
# devDependency: run `npm ci` in editors/vscode first). vsce puts the production dependencies
# (vscode-languageclient and what it needs) from node_modules into the package.
#
#   scripts/package.sh [OUTPUT_DIR]        (default: editors/vscode/dist)
#   npm run package -- [OUTPUT_DIR]
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$here/dist}
mkdir -p "$out"
out=$(cd "$out" && pwd)
cd "$here"
if [ ! -x node_modules/.bin/vsce ] || [ ! -d node_modules/vscode-languageclient ]; then
  echo "package.sh: the packages are not installed: run \`npm ci\` in $here first" >&2
  exit 1
fi
name=$(node -p "require('./package.json').name")
version=$(node -p "require('./package.json').version")
vsix="$out/$name-$version.vsix"
rm -f "$vsix"
# No --no-dependencies: the client is not bundled, so vsce must add node_modules' production
# dependencies. stdin from /dev/null: vsce must not wait for an answer to a question.
# The project has no public repository to name in package.json; vsce would ask for one.
node_modules/.bin/vsce package --allow-missing-repository --out "$vsix" </dev/null
echo "$vsix"
