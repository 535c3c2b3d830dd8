#!/usr/bin/env bash
# npm_install.sh: installs the pinned deployment linters (package.json, package-lock.json) into a
# folder under the build tree, never the source tree. Reinstalls only when the lock changed.
# Usage: npm_install.sh SRC_DIR DEST_DIR. Exit 77 (CTest skip) when npm is absent, 1 on failure.
set -euo pipefail
src=$1 dest=$2
if ! command -v npm >/dev/null 2>&1 || ! command -v node >/dev/null 2>&1; then
  echo "SKIP: npm/node not installed (scripts/bootstrap installs them); deployment linters not run"
  exit 77
fi
mkdir -p "$dest"
# The stamp is written only after a complete install, so an interrupted one is redone.
if [ -d "$dest/node_modules" ] && cmp -s "$src/package-lock.json" "$dest/installed-lock.json"; then
  echo "npm_install: linters already installed in $dest"
  exit 0
fi
cp "$src/package.json" "$src/package-lock.json" "$src/.npmrc" "$dest/"
cd "$dest"
# npm ci installs exactly the lock; no audit or funding calls.
npm ci --no-audit --no-fund --loglevel=error
cp package-lock.json installed-lock.json
echo "npm_install: installed $(node -p 'Object.keys(require("./package.json").dependencies).join(", ")')"
