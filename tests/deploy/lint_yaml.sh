#!/usr/bin/env bash
# lint_yaml.sh: yamllint (Debian) in strict mode over the compose file and Kubernetes manifests,
# with docker/.yamllint; warnings fail too.
# Usage: lint_yaml.sh DOCKER_DIR. Exit 1 on any finding or when yamllint is missing.
set -euo pipefail
dir=$1
if ! command -v yamllint >/dev/null 2>&1; then
  echo "lint_yaml: yamllint not installed (scripts/bootstrap installs it from scripts/packages/test.txt)"
  exit 1
fi
files=("$dir/compose.yaml" "$dir"/k8s/*.yaml)
yamllint --strict -f parsable -c "$dir/.yamllint" "${files[@]}"
echo "lint_yaml: ok (${#files[@]} files)"
