#!/usr/bin/env bash
# lint_dockerfile.sh: runs the pinned dockerfilelint (npm) on docker/Dockerfile and requires zero
# findings; first proves the linter reports a known-bad Dockerfile, so a silent linter fails too.
# Usage: lint_dockerfile.sh DOCKERFILE NODE_MODULES_DIR. Exit 77 (skip) when npm is absent.
set -euo pipefail
dockerfile=$1 modules=$2
if ! command -v npm >/dev/null 2>&1 || ! command -v node >/dev/null 2>&1; then
  echo "SKIP: npm/node not installed; dockerfilelint not run"
  exit 77
fi
lint="$modules/.bin/dockerfilelint"
if [ ! -x "$lint" ]; then
  echo "lint_dockerfile: $lint missing (the deploy_npm_install test installs it)"
  exit 1
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# dockerfilelint reads .dockerfilelintrc from the current directory: run it from an empty one so
# no stray configuration switches rules off.
cd "$tmp"
printf 'FROM debian:bookworm-slim\nRUN apt-get update && apt-get install curl\n' >bad.Dockerfile
if "$lint" -j bad.Dockerfile >bad.json; then
  echo "lint_dockerfile: dockerfilelint accepted a Dockerfile without -y/--no-install-recommends"
  exit 1
fi
if ! grep -q 'apt-get_missing_param\|Missing parameter' bad.json; then
  echo "lint_dockerfile: dockerfilelint's report on the bad Dockerfile lacks the expected finding:"
  cat bad.json
  exit 1
fi
if ! "$lint" "$dockerfile"; then
  echo "lint_dockerfile: dockerfilelint found problems in $dockerfile"
  exit 1
fi
echo "lint_dockerfile: ok"
