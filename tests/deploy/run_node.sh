#!/usr/bin/env bash
# run_node.sh: runs a node script of tests/deploy with the installed linters on NODE_PATH.
# Usage: run_node.sh NODE_MODULES_DIR SCRIPT ARGS... Exit 77 (skip) when npm is absent.
set -euo pipefail
modules=$1
shift
if ! command -v npm >/dev/null 2>&1 || ! command -v node >/dev/null 2>&1; then
  echo "SKIP: npm/node not installed; $(basename "$1") not run"
  exit 77
fi
if [ ! -d "$modules" ]; then
  echo "run_node: $modules missing (the deploy_npm_install test installs it)"
  exit 1
fi
NODE_PATH=$modules exec node "$@"
