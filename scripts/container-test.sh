#!/usr/bin/env bash
# The containers for real: builds the image from the Dockerfile with podman, runs the
# server container and checks its health (the image's own HEALTHCHECK and smd-client
# health), a generation through smd-client and /metrics; then brings up the Compose
# stack (deploy/compose: smd-server, Prometheus, the load job) with podman-compose,
# checks that its Prometheus scrapes the server, and evaluates every Grafana dashboard
# panel's PromQL against it (each must return data under load). Grafana itself is not
# packaged in Debian, so it is not started here.
#
#   scripts/container-test.sh          (needs podman, runc, debootstrap, podman-compose)
#   SMD_CONTAINER_IMAGE=smd:latest scripts/container-test.sh    (an image already built)
# Exit status 0 when every check passes; 77 (skipped) as a CTest test unless
# SMD_CONTAINER_TESTS=1 (scripts/test.sh sets it in CI) or without podman outside CI. The
# image build reuses the host build's objects through ccache (5 minutes on 2 cores
# after a host build; about an hour with nothing in ccache).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -n "${SMD_UNDER_CTEST:-}" ] && [ "${SMD_CONTAINER_TESTS:-0}" != "1" ]; then
  echo "container-test: skipped (set SMD_CONTAINER_TESTS=1 to build and run the image)"
  exit 77
fi
if ! command -v podman >/dev/null || ! command -v podman-compose >/dev/null; then
  echo "container-test: podman or podman-compose missing (scripts/install-deps.sh installs them)"
  [ "${CI:-}" = "true" ] && exit 1
  exit 77
fi
source scripts/podman-env.sh
client="${SMD_BUILD_DIR:-build}/client/smd-client"
tag="${SMD_CONTAINER_IMAGE:-smd:ci}"
work="$(mktemp -d)"
name="smd-ci-$$"
project="smdci$$"
free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
cleanup() {
  $PODMAN rm -f "$name" >/dev/null 2>&1 || true
  for service in smd prometheus load; do $PODMAN rm -f "${project}_${service}_1" >/dev/null 2>&1 || true; done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "container-test: FAIL: $*"; exit 1; }
wait_healthy() {  # address, seconds
  for _ in $(seq "$2"); do
    if "$client" health --server "$1" --deadline 2 >/dev/null 2>&1; then return 0; fi
    sleep 1
  done
  return 1
}

echo "== image"
if [ -z "${SMD_CONTAINER_IMAGE:-}" ]; then scripts/container-image.sh "$tag"; fi

echo "== server container"
grpc=$(free_port); metrics=$(free_port)
$PODMAN run -d --name "$name" --network=host \
  -e SMD_ADDRESS="127.0.0.1:$grpc" -e SMD_METRICS_ADDRESS="127.0.0.1:$metrics" "$tag" >/dev/null
wait_healthy "127.0.0.1:$grpc" 180 || { $PODMAN logs "$name" | tail -20; fail "the server container never became SERVING"; }
# The image's HEALTHCHECK runs smd-client health inside the container; it uses the
# default port, so check it against the container's own command line instead.
$PODMAN exec "$name" smd-client health --server "127.0.0.1:$grpc" || fail "smd-client health inside the container"
[ "$($PODMAN image inspect --format '{{.Config.User}}' "$tag")" = "10001" ] || fail "the image does not run as user 10001"
$PODMAN image inspect --format '{{json .HealthCheck}}' "$tag" | grep -q 'smd-client' || fail "no HEALTHCHECK in the image"
"$client" generate --server "127.0.0.1:$grpc" --text "a person walks forward" --frames 20 --steps 5 \
  --seed 1 --out "$work/walk.glb"
[ -s "$work/walk.glb" ] || fail "no motion from the container"
# A word the model never saw is mapped through the image's WordNet database, and said so.
"$client" generate --server "127.0.0.1:$grpc" --text "a woman bolts forward" --frames 20 --steps 5 \
  --seed 1 --out "$work/bolt.glb" 2>"$work/bolt.err" || { cat "$work/bolt.err"; fail "a paraphrase"; }
grep -q 'words mapped through WordNet: "bolts"' "$work/bolt.err" ||
  { cat "$work/bolt.err"; fail "the container's server did not map \"bolts\" through WordNet"; }
scrape=$(/usr/bin/python3 -c 'import sys, urllib.request; print(urllib.request.urlopen(sys.argv[1]).read().decode())' \
  "http://127.0.0.1:$metrics/metrics")
grep -q 'smd_requests_total{code="OK"} 2' <<<"$scrape" || fail "/metrics"
$PODMAN rm -f "$name" >/dev/null

# Debian's podman-compose 1.0.3 adds a project network (--net, --network-alias) even to
# services with network_mode: host, which podman refuses; newer podman-compose and docker
# compose run the file as it is. So the stack is started from the podman commands
# podman-compose would run (--dry-run), without those two options.
# (The dry run lists a service more than once, and its dependencies too: one command per
# service asked for.)
compose_up() {
  local plan
  plan=$(cd deploy/compose && podman-compose -p "$project" --dry-run -f compose.yaml up -d "$@" 2>/dev/null)
  for service in "$@"; do
    command=$(grep '^podman run ' <<<"$plan" | grep -m1 -- "com.docker.compose.service=$service " |
              sed -E 's/ --net [^ ]+ --network-alias [^ ]+//; s/--entrypoint \["([^"]+)"\]/--entrypoint \1/')
    [ -n "$command" ] || fail "podman-compose planned nothing for $service"
    eval "$command" >/dev/null || fail "$command"
  done
}

echo "== compose stack"
export SMD_IMAGE="$tag" SMD_GRPC_PORT=$(free_port) SMD_METRICS_PORT=$(free_port) \
  SMD_PROMETHEUS_PORT=$(free_port) SMD_LOAD_RATE=2 SMD_LOAD_REQUESTS=80
(cd deploy/compose &&
   podman-compose -p "$project" --podman-build-args "--pull=never --network=host --format docker" \
     -f compose.yaml build prometheus)
compose_up smd prometheus
wait_healthy "127.0.0.1:$SMD_GRPC_PORT" 180 || fail "the compose smd service never became SERVING"
compose_up load
sleep 25  # load running, several scrapes
/usr/bin/python3 - "$SMD_PROMETHEUS_PORT" deploy/compose/grafana/dashboards/smd.json <<'PY'
import json, sys, time, urllib.parse, urllib.request
port, dashboard = sys.argv[1], sys.argv[2]
def query(expr):
    url = "http://127.0.0.1:%s/api/v1/query?%s" % (port, urllib.parse.urlencode({"query": expr}))
    return json.load(urllib.request.urlopen(url, timeout=10))["data"]["result"]
up = query('up{job="smd"}')
assert up and up[0]["value"][1] == "1", "Prometheus does not scrape smd: %s" % up
failed = []
for panel in json.load(open(dashboard))["panels"]:
    for target in panel["targets"]:
        for attempt in range(6):  # rates need a few scrapes
            result = query(target["expr"])
            values = [r["value"][1] for r in result]
            if result and any(v not in ("NaN", "+Inf", "-Inf") for v in values):
                break
            time.sleep(5)
        print("panel %-50s %-70s -> %s" % (panel["title"][:50], target["expr"][:70], values[:3]))
        if not result:
            failed.append(target["expr"])
if failed:
    sys.exit("no data for: %s" % failed)
print("prometheus scrapes smd; every dashboard panel's query returns data")
PY
echo "container-test: all checks passed"
