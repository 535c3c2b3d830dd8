#!/usr/bin/env bash
# check_image_commands.sh: runs the image's own commands against the built daemon, on loopback:
# the command each runs (compose.yaml's command or the Deployment's args, else the Dockerfile's CMD),
# as it is, under the image's ENV, the environment of compose.yaml and then of the Kubernetes
# Deployment, and NASHGRID_PORT (a free port) and NASHGRID_BIND=127.0.0.1 as `docker run -e` sets
# them, must listen on that port (flags in a command would win over the environment), pass the
# Dockerfile's HEALTHCHECK command and the Deployment's probe paths (200), then exit 0 on SIGTERM,
# after which the HEALTHCHECK must fail. So a deployment file that sets a value nashgridd rejects, or probes a
# path it does not serve, fails here. An environment naming a shared job store
# (NASHGRID_JOB_STORE=redis://HOST:PORT/DB) gets a redis-server started here on a free loopback port
# in place of HOST:PORT (the database kept), since readiness needs the store to answer; without
# redis-server that fails, as the readiness probe would.
# Usage: check_image_commands.sh DOCKER_DIR NASHGRIDD. Exit 0 when all hold, 1 otherwise.
set -euo pipefail
dir=$1 daemon=$2
for tool in python3 curl; do
  command -v "$tool" >/dev/null 2>&1 || { echo "check_image_commands: $tool missing"; exit 1; }
done
tmp=$(mktemp -d)
pid=""
redis_pid="" redis_port=""
cleanup() {
  if [ -n "$pid" ]; then kill -KILL "$pid" 2>/dev/null || true; fi
  if [ -n "$redis_pid" ]; then
    kill -KILL "$redis_pid" 2>/dev/null || true
    wait "$redis_pid" 2>/dev/null || true
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT

# Extract the commands, the environments and the probe paths (python3-yaml is a build package).
python3 - "$dir" "$tmp" <<'EOF'
import json, os, re, sys
import yaml
d, out = sys.argv[1], sys.argv[2]
text = re.sub(r"\\\n", "", open(os.path.join(d, "Dockerfile")).read())
runtime = text.split("\nFROM ")[-1]
cmd = json.loads(re.search(r"^CMD (\[.*\])$", runtime, re.M).group(1))
image_env = {}
for m in re.finditer(r"^ENV (.*)$", runtime, re.M):
    for kv in m.group(1).split():
        k, _, v = kv.partition("=")
        image_env[k] = v
hc = json.loads(re.search(r"^HEALTHCHECK .*?CMD (\[.*\])$", runtime, re.M).group(1))
compose = yaml.safe_load(open(os.path.join(d, "compose.yaml")))["services"]["nashgridd"]
cenv = compose.get("environment") or {}
if isinstance(cenv, list):
    cenv = dict(e.split("=", 1) for e in cenv)
dep = yaml.safe_load(open(os.path.join(d, "k8s", "deployment.yaml")))
c = next(x for x in dep["spec"]["template"]["spec"]["containers"] if x["name"] == "nashgridd")
kenv = {}
for e in c.get("env", []):
    # resourceFieldRef limits.cpu with divisor 1 yields the CPU limit rounded up.
    kenv[e["name"]] = str(e["value"]) if "value" in e else "2"
ccmd = compose.get("command") or cmd
kcmd = (c.get("command") or []) + (c.get("args") or []) or cmd
probes = [c[p]["httpGet"]["path"] for p in ("startupProbe", "livenessProbe", "readinessProbe") if p in c]
def lines(name, items):
    with open(os.path.join(out, name), "w") as f:
        f.write("".join(str(i) + "\n" for i in items))
lines("cmd.compose", ccmd)
lines("cmd.k8s", kcmd)
lines("env.image", ["%s=%s" % kv for kv in image_env.items()])
lines("hc", hc)
lines("env.compose", ["%s=%s" % kv for kv in cenv.items()])
lines("env.k8s", ["%s=%s" % kv for kv in kenv.items()])
lines("probes", probes)
EOF

mapfile -t image_env <"$tmp/env.image"
mapfile -t hc <"$tmp/hc"
mapfile -t probes <"$tmp/probes"
problems=0
fail() {
  echo "check_image_commands: $*"
  problems=$((problems + 1))
}
[ "${hc[0]}" = nashgridd ] || fail "HEALTHCHECK must run nashgridd, not ${hc[0]}"

# A redis-server on a free loopback port for the environments that name a job store.
start_redis() {
  [ -n "$redis_port" ] && return 0
  command -v redis-server >/dev/null 2>&1 || return 1
  redis_port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  redis-server --port "$redis_port" --bind 127.0.0.1 --save "" --appendonly no --daemonize no \
    --loglevel warning >"$tmp/redis.log" 2>&1 &
  redis_pid=$!
  for _ in $(seq 100); do
    python3 -c 'import socket, sys; s = socket.create_connection(("127.0.0.1", int(sys.argv[1])), 1); s.sendall(b"PING\r\n"); sys.exit(0 if s.recv(7).startswith(b"+PONG") else 1)' "$redis_port" 2>/dev/null && return 0
    sleep 0.05
  done
  return 1
}

for envname in compose k8s; do
  mapfile -t env <"$tmp/env.$envname"
  for i in "${!env[@]}"; do
    case "${env[$i]}" in
      NASHGRID_JOB_STORE=redis://*)
        db=$(sed -n 's|^NASHGRID_JOB_STORE=redis://[^/]*\(/[0-9]*\)\{0,1\}$|\1|p' <<<"${env[$i]}")
        start_redis || fail "$envname environment: names a job store but redis-server cannot start here"
        env[i]="NASHGRID_JOB_STORE=redis://127.0.0.1:${redis_port:-1}${db}"
        ;;
    esac
  done
  mapfile -t cmd <"$tmp/cmd.$envname"
  before=$problems
  [ "${cmd[0]}" = nashgridd ] || fail "$envname: the command must start nashgridd, not ${cmd[0]}"
  want=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  run_env=("${image_env[@]}" "${env[@]}" "NASHGRID_PORT=$want" "NASHGRID_BIND=127.0.0.1")
  out=("$daemon" "${cmd[@]:1}")
  : >"$tmp/log"
  env -u NASHGRID_PORT -u NASHGRID_BIND "${run_env[@]}" "${out[@]}" >"$tmp/log" 2>&1 &
  pid=$!
  port=""
  for _ in $(seq 100); do
    port=$(sed -n 's/.*"event":"listening".*"port":\([0-9]*\).*/\1/p' "$tmp/log" | head -n1)
    [ -n "$port" ] && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if [ -z "$port" ]; then
    fail "$envname environment: nashgridd did not start: $(head -c 400 "$tmp/log")"
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    pid=""
    continue
  fi
  [ "$port" = "$want" ] || fail "$envname environment: NASHGRID_PORT=$want ignored, listening on $port (a flag in the command wins over the environment)"
  hc_cmd=("$daemon" "${hc[@]:1}")
  env -u NASHGRID_PORT -u NASHGRID_BIND "${run_env[@]}" "${hc_cmd[@]}" >/dev/null 2>&1 || fail "$envname environment: the HEALTHCHECK command failed on a live daemon"
  for path in "${probes[@]}"; do
    code=$(curl -s -o /dev/null -w '%{http_code}' --max-time 5 "http://127.0.0.1:$port$path" || true)
    [ "$code" = 200 ] || fail "$envname environment: probe $path answered $code, want 200"
  done
  kill -TERM "$pid"
  rc=0
  for _ in $(seq 400); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    fail "$envname environment: nashgridd still running 40 s after SIGTERM"
    kill -KILL "$pid"
  fi
  wait "$pid" || rc=$?
  pid=""
  [ "$rc" -eq 0 ] || fail "$envname environment: nashgridd exited $rc after SIGTERM, want 0"
  if env -u NASHGRID_PORT -u NASHGRID_BIND "${run_env[@]}" "${hc_cmd[@]}" >/dev/null 2>&1; then
    fail "$envname environment: the HEALTHCHECK passed with the daemon stopped"
  fi
  if [ "$problems" -eq "$before" ]; then
    echo "check_image_commands: $envname environment ok (port $port, probes ${probes[*]})"
  fi
done
[ "$problems" -eq 0 ]
