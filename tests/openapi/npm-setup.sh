#!/usr/bin/env bash
# npm-setup.sh SRC DEST: installs the pinned npm packages of SRC (package.json, package-lock.json,
# .npmrc) into DEST, outside the source tree. Quick when DEST is already up to date.
set -euo pipefail
src=$1 dest=$2
mkdir -p "$dest"
if [ -d "$dest/node_modules" ] && cmp -s "$src/package-lock.json" "$dest/package-lock.json"; then
  exit 0
fi
cp "$src/package.json" "$src/package-lock.json" "$src/.npmrc" "$dest/"
cd "$dest"
npm ci --no-audit --no-fund --loglevel=error
