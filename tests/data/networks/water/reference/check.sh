#!/usr/bin/env bash
# check.sh WATER_DIR DEST_DIR: installs the pinned epanet-js of WATER_DIR/reference (package.json,
# package-lock.json, .npmrc) into DEST_DIR under the build tree, then re-runs hydraulics.mjs on
# each committed fixture's network and checks the fixture still matches EPANET to 1e-9.
# Exit 77 (CTest skip) when npm or node is absent, 1 on a mismatch or a failed install.
set -euo pipefail
water=$1 dest=$2
ref=$water/reference
if ! command -v npm >/dev/null 2>&1 || ! command -v node >/dev/null 2>&1; then
  echo "SKIP: npm/node not installed (scripts/bootstrap installs them); EPANET fixtures not checked"
  exit 77
fi
mkdir -p "$dest"
# The stamp is written only after a complete install, so an interrupted one is redone.
if [ ! -d "$dest/node_modules" ] || ! cmp -s "$ref/package-lock.json" "$dest/installed-lock.json"; then
  cp "$ref/package.json" "$ref/package-lock.json" "$ref/.npmrc" "$dest/"
  (cd "$dest" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$ref/package-lock.json" "$dest/installed-lock.json"
fi
for net in Net1 Net3 dw-si hw-controls; do
  node "$ref/hydraulics.mjs" --modules "$dest" --check "$water/$net.inp" "$water/$net.hydraulics.json"
done
