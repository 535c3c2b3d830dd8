#!/usr/bin/env bash
# check_packages.sh: proves docker/Dockerfile installs its Debian packages only from
# scripts/packages/*.txt, and that every shared library the given binaries load belongs to a
# package the runtime stage gets (runtime.txt, what apt pulls in for it, or the base image).
#
# Usage: check_packages.sh --dockerfile FILE --packages DIR [--sanitized] [--self-test] BINARY...
#   --sanitized  ignore the sanitizer runtimes (libasan, libubsan) an NG_SANITIZE build links.
#   --self-test  run the checks on known-bad copies of the inputs and fail unless each is caught.
#   --dockerfile-only  check only the Dockerfile part (no BINARY needed).
# Exit 0 when all checks pass, 1 with one line per problem otherwise, 2 on a usage error.
# The library part resolves libraries with ldd and dpkg -S on this machine, a Debian like the
# image's base; a library that no package owns is reported, never skipped.
set -euo pipefail

dockerfile="" pkgdir="" sanitized=0 selftest=0 dfonly=0
binaries=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dockerfile) dockerfile=$2; shift 2 ;;
    --packages) pkgdir=$2; shift 2 ;;
    --sanitized) sanitized=1; shift ;;
    --self-test) selftest=1; shift ;;
    --dockerfile-only) dfonly=1; shift ;;
    -*) echo "check_packages: unknown option $1" >&2; exit 2 ;;
    *) binaries+=("$1"); shift ;;
  esac
done
if [ -z "$dockerfile" ] || [ -z "$pkgdir" ] || { [ "${#binaries[@]}" -eq 0 ] && [ "$dfonly" -eq 0 ]; }; then
  echo "usage: check_packages.sh --dockerfile FILE --packages DIR [--sanitized] BINARY..." >&2
  exit 2
fi
self=$(readlink -f "$0")

# list_packages FILE: the package names of a list (comments and blank lines dropped).
list_packages() { sed -e 's/#.*//' -e 's/[[:space:]]//g' -e '/^$/d' "$1"; }

# check_dockerfile DOCKERFILE: the first stage installs exactly build.txt and the last stage
# exactly runtime.txt, each through one apt-get install whose only operands are options and the
# array read from the copied list; no stage installs packages any other way.
check_dockerfile() {
  local df=$1 problems=0
  local joined
  # One instruction per line: join backslash continuations, drop comments.
  joined=$(sed -e ':a' -e '/\\$/N; s/\\\n//; ta' "$df" | grep -v '^[[:space:]]*#' || true)
  local nstages
  nstages=$(grep -c '^FROM ' <<<"$joined" || true)
  if [ "$nstages" -lt 2 ]; then
    echo "Dockerfile: expected a multi-stage build, found $nstages stage(s)"
    return 1
  fi
  local stage list body installs count word
  for stage in $(seq 1 "$nstages"); do
    body=$(awk -v s="$stage" '/^FROM /{n++} n==s' <<<"$joined")
    installs=$(grep -Eo '(apt-get|apt|aptitude)( [^&;|]*)? install[^&;|]*|dpkg +(-i|--install)' <<<"$body" || true)
    count=$(grep -c . <<<"$installs" || true)
    if [ "$stage" -eq 1 ]; then
      list=build
    elif [ "$stage" -eq "$nstages" ]; then
      list=runtime
    else
      if [ "$count" -ne 0 ]; then
        echo "Dockerfile stage $stage: installs packages; only the build and runtime stages may"
        problems=$((problems + 1))
      fi
      continue
    fi
    if ! grep -Eq "^COPY +scripts/packages/$list\.txt +/tmp/packages/$list\.txt *$" <<<"$body"; then
      echo "Dockerfile stage $stage: must COPY scripts/packages/$list.txt /tmp/packages/$list.txt"
      problems=$((problems + 1))
    fi
    if [ "$count" -ne 1 ] || [[ "$installs" != "apt-get install "* ]]; then
      echo "Dockerfile stage $stage: expected exactly one apt-get install, found $count: ${installs//$'\n'/; }"
      problems=$((problems + 1))
      continue
    fi
    for word in ${installs#apt-get install}; do
      case "$word" in
        -*) ;;
        '"${packages[@]}"') ;;
        *)
          echo "Dockerfile stage $stage: apt-get install names '$word' directly;" \
            "list it in scripts/packages/$list.txt instead"
          problems=$((problems + 1))
          ;;
      esac
    done
    if ! grep -Fq "mapfile -t packages < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' -e '/^\$/d' /tmp/packages/$list.txt)" <<<"$body"; then
      echo "Dockerfile stage $stage: the packages array must be read from /tmp/packages/$list.txt"
      problems=$((problems + 1))
    fi
  done
  [ "$problems" -eq 0 ]
}

# owners: reads "LIB PATH" lines and prints "LIB PATH PACKAGE" with the Debian package owning each
# library (following symlinks and the /usr merge), PACKAGE "-" when none does. One dpkg -S call.
owners() {
  local -a libs=() paths=() cands=()
  local lib path real c
  while read -r lib path; do
    libs+=("$lib")
    paths+=("$path")
    real=$(readlink -f "$path")
    for c in "$path" "$real" "${path#/usr}" "/usr$path" "${real#/usr}" "/usr$real"; do
      cands+=("$c")
    done
  done
  [ "${#libs[@]}" -eq 0 ] && return 0
  local map
  map=$(dpkg -S "${cands[@]}" 2>/dev/null | grep -E '^[^ ]+: /' || true)
  # dpkg -S prints "pkg[:arch][, pkg2...]: /path"; the first candidate with an owner wins.
  local i
  for i in "${!libs[@]}"; do
    echo "@ ${libs[$i]} ${paths[$i]} ${cands[*]:$((i * 6)):6}"
  done | awk -v map="$map" '
    BEGIN {
      n = split(map, lines, "\n")
      for (i = 1; i <= n; i++) {
        k = index(lines[i], ": /"); if (!k || lines[i] ~ /^diversion/) continue
        pkg = substr(lines[i], 1, k - 1); sub(/,.*/, "", pkg); sub(/:.*/, "", pkg)
        own[substr(lines[i], k + 2)] = pkg
      }
    }
    { pkg = "-"; for (i = 4; i <= NF; i++) if ($i in own) { pkg = own[$i]; break }; print $2, $3, pkg }'
}

# ldd_libs BINARY: "LIB PATH" for each library ldd resolves; "LIB not-found" for missing ones.
ldd_libs() {
  ldd "$1" | awk '
    $2 == "=>" && $3 == "not" { print $1, "not-found"; next }
    $2 == "=>" && $3 ~ /^\// { print $1, $3; next }
    $1 ~ /^\// { n = split($1, a, "/"); print a[n], $1 }'
}

# closure SEED...: the installed packages reachable from the seeds over Pre-Depends and Depends
# (first alternative, or an installed provider of a virtual package), as apt would install them.
closure() {
  dpkg-query -W -f='${Package}\t${Provides}\t${Pre-Depends}, ${Depends}\n' |
    awk -F'\t' -v seeds="$*" '
      function name(s) { sub(/\(.*/, "", s); gsub(/[[:space:]]/, "", s); sub(/:.*/, "", s); return s }
      {
        pkg = $1; inst[pkg] = 1
        np = split($2, pv, ","); for (i = 1; i <= np; i++) { v = name(pv[i]); if (v != "" && !(v in prov)) prov[v] = pkg }
        deps[pkg] = $3
      }
      END {
        ns = split(seeds, s, " "); q = 0
        for (i = 1; i <= ns; i++) { queue[++q] = s[i] }
        for (h = 1; h <= q; h++) {
          p = queue[h]
          if (!(p in inst) && (p in prov)) p = prov[p]
          if (!(p in inst) || (p in seen)) continue
          seen[p] = 1; print p
          nd = split(deps[p], d, ",")
          for (i = 1; i <= nd; i++) { split(d[i], alt, "|"); a = name(alt[1]); if (a != "") queue[++q] = a }
        }
      }'
}

# check_libraries PKGDIR BINARY...: every library ldd resolves for the binaries is owned by a
# package in the runtime set; the binaries' direct NEEDED libraries must come from runtime.txt
# itself or the base image, not only as some other package's dependency.
check_libraries() {
  local dir=$1 problems=0
  shift
  local runtime base allowed
  runtime=$(list_packages "$dir/runtime.txt")
  # debian:*-slim is the Essential packages plus apt, with their dependencies.
  local -a seeds runtime_list
  mapfile -t seeds < <(dpkg-query -W -f='${Package} ${Essential}\n' | awk '$2 == "yes" {print $1}')
  mapfile -t runtime_list <<<"$runtime"
  base=$(closure "${seeds[@]}" apt | sort -u)
  allowed=$( (closure "${runtime_list[@]}"; echo "$base") | sort -u)
  local bin
  for bin in "$@"; do
    if [ ! -x "$bin" ]; then
      echo "$bin: not an executable (build it first)"
      problems=$((problems + 1))
      continue
    fi
    local needed
    needed=$(readelf -d "$bin" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
    local lib path pkg nlibs=0
    while read -r lib path pkg; do
      nlibs=$((nlibs + 1))
      if [ "$path" = not-found ]; then
        echo "$bin: $lib not found on this machine"
        problems=$((problems + 1))
        continue
      fi
      if [ "$pkg" = - ]; then
        echo "$bin: $lib ($path) belongs to no Debian package; the image cannot get it"
        problems=$((problems + 1))
        continue
      fi
      if [ "$sanitized" -eq 1 ] && [[ "$pkg" =~ ^lib(asan|ubsan|lsan|tsan)[0-9]*$ ]]; then
        continue
      fi
      if ! grep -qx "$pkg" <<<"$allowed"; then
        echo "$bin: $lib comes from $pkg, which the runtime stage does not install; add $pkg to $dir/runtime.txt"
        problems=$((problems + 1))
      elif grep -qx "$lib" <<<"$needed" && ! grep -qx "$pkg" <<<"$runtime" && ! grep -qx "$pkg" <<<"$base"; then
        echo "$bin: links $lib directly, but its package $pkg is only an indirect dependency; list it in $dir/runtime.txt"
        problems=$((problems + 1))
      fi
    done < <(ldd_libs "$bin" | owners)
    if [ "$nlibs" -eq 0 ]; then
      echo "$bin: ldd resolved no library (not a dynamic executable?)"
      problems=$((problems + 1))
    fi
  done
  [ "$problems" -eq 0 ]
}

# self_test: each known-bad variant of the inputs must fail with the expected message.
self_test() {
  local tmp failed=0 total=0
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' RETURN
  # expect NAME PATTERN ARGS...: the checker run with ARGS fails and prints PATTERN.
  expect() {
    local name=$1 pattern=$2 out
    shift 2
    total=$((total + 1))
    if out=$("$self" "$@" 2>&1); then
      echo "not caught: $name (checker passed)"
      failed=$((failed + 1))
    elif ! grep -Eq -- "$pattern" <<<"$out"; then
      echo "not caught as expected: $name; got: $out"
      failed=$((failed + 1))
    fi
  }
  local san=()
  [ "$sanitized" -eq 1 ] && san=(--sanitized)

  # (That the real inputs pass is the plain run's job; here only the bad variants.)
  # A runtime.txt missing the package of a library the binary links directly.
  local victim="" lib path pkg
  while read -r lib path pkg; do
    if list_packages "$pkgdir/runtime.txt" | grep -qx "$pkg"; then
      victim=$pkg
      break
    fi
  done < <(ldd_libs "${binaries[0]}" | owners)
  if [ -n "$victim" ]; then
    mkdir -p "$tmp/drop"
    cp "$pkgdir"/*.txt "$tmp/drop/"
    grep -vx "$victim" "$pkgdir/runtime.txt" >"$tmp/drop/runtime.txt"
    expect "runtime.txt without $victim" "$victim" \
      --dockerfile "$dockerfile" --packages "$tmp/drop" "${san[@]}" "${binaries[0]}"
  else
    echo "self-test: ${binaries[0]} links no library from runtime.txt; cannot test a missing one"
    failed=$((failed + 1))
    total=$((total + 1))
  fi

  # A package spelt out in the runtime stage's apt-get install.
  sed -e 's|--no-install-recommends "${packages\[@\]}"|--no-install-recommends "${packages[@]}" curl|' \
    "$dockerfile" >"$tmp/Dockerfile.literal"
  sed -i '0,/--no-install-recommends "${packages\[@\]}" curl/s//--no-install-recommends "${packages[@]}"/' \
    "$tmp/Dockerfile.literal"
  expect "literal package in the runtime stage" "names 'curl' directly" \
    --dockerfile "$tmp/Dockerfile.literal" --packages "$pkgdir" --dockerfile-only

  # The runtime stage fed from the build list.
  awk '/^FROM /{n++} n>=2 {gsub(/runtime\.txt/, "build.txt")} {print}' "$dockerfile" >"$tmp/Dockerfile.swapped"
  expect "runtime stage reading build.txt" "COPY scripts/packages/runtime.txt" \
    --dockerfile "$tmp/Dockerfile.swapped" --packages "$pkgdir" --dockerfile-only

  # A listed package installed by a hidden second RUN.
  awk '{print} /^FROM .* AS runtime/ {print "RUN apt-get update && apt-get install -y --no-install-recommends libjansson4 && rm -rf /var/lib/apt/lists/*"}' \
    "$dockerfile" >"$tmp/Dockerfile.second"
  expect "second apt-get install in the runtime stage" "exactly one apt-get install" \
    --dockerfile "$tmp/Dockerfile.second" --packages "$pkgdir" --dockerfile-only

  echo "$((total - failed)) passed, $failed failed"
  [ "$failed" -eq 0 ]
}

if [ "$selftest" -eq 1 ]; then
  self_test
  exit $?
fi

status=0
check_dockerfile "$dockerfile" || status=1
if [ "$dfonly" -eq 0 ]; then
  check_libraries "$pkgdir" "${binaries[@]}" || status=1
fi
if [ "$status" -eq 0 ] && [ "$dfonly" -eq 1 ]; then
  echo "check_packages: ok (Dockerfile only)"
elif [ "$status" -eq 0 ]; then
  echo "check_packages: ok (${binaries[*]##*/} against $(list_packages "$pkgdir/runtime.txt" | wc -l) runtime packages)"
fi
exit "$status"
