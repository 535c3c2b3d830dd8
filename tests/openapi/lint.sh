#!/usr/bin/env bash
# lint.sh NPM_DIR SPEC: lints the OpenAPI document with Redocly's recommended rules; errors fail.
set -euo pipefail
npm_dir=$1 spec=$2
"$npm_dir/node_modules/.bin/redocly" lint --format=stylish "$spec"
