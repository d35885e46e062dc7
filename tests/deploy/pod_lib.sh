# Shared by the deployment tests (sourced): failures counted, container health awaited, and the
# host's own executables run inside a pod's network namespace, so that every packet stays on the
# pod's loopback.
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# wait_healthy CONTAINER [SECONDS]: waits (default 30 s) for the container's health check to pass.
wait_healthy() {
  local container=$1 seconds=${2:-30}
  for _ in $(seq $((seconds * 2))); do
    podman healthcheck run "$container" > /dev/null 2>&1 && return 0
    sleep 0.5
  done
  fail "$container never became healthy: $(podman logs --tail 5 "$container" 2>&1)"
  return 1
}

# pod_netns POD: the network namespace of the pod's infra container, for nsenter --net.
pod_netns() {
  local infra
  infra=$(podman pod inspect "$1" --format '{{.InfraContainerID}}') || return 1
  echo "/proc/$(podman inspect --format '{{.State.Pid}}' "$infra")/ns/net"
}

# finish NAME: the test's verdict from the failures counted.
finish() {
  if ((failures > 0)); then
    echo "$failures check(s) failed"
    exit 1
  fi
  echo "ok: $1"
}
