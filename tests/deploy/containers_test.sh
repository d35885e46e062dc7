#!/usr/bin/env bash
# The four services in their own containers, in one podman pod whose network is its loopback only
# (--network none: nothing leaves the pod). Builds the images with no registry
# (deploy/build-images.sh), checks they run as non-root and report healthy, then drives them from
# outside the containers: designate-cli and the system test's ground-truth checks run on the host
# inside the pod's network namespace (nsenter), so every packet stays on the pod's loopback.
# Fault cases: perception killed mid-designation (UNAVAILABLE, the arm unchanged, recovery after a
# restart), and the orchestrator restarted (the audit log, on a volume, is kept).
# Fails with the reason, never skips, when containers cannot run here.
# Usage: containers_test.sh BIN_DIR DEPLOY_DIR
set -u
bin=$(cd "$1" && pwd)
deploy=$(cd "$2" && pwd)
tag=ctest-$$
pod=designate-ctest-$$
work=$(mktemp -d)
source "$(dirname "${BASH_SOURCE[0]}")/pod_lib.sh"
cleanup() {
  podman pod rm -f "$pod" > /dev/null 2>&1
  for s in hardware-gateway perception kinematics orchestrator; do podman rmi -f "designate-$s:$tag" > /dev/null 2>&1; done
  rm -rf "$work"
}
trap cleanup EXIT

"$deploy/setup-podman.sh" || { echo "FAIL: podman cannot be set up here (deploy/setup-podman.sh)"; exit 1; }
"$deploy/build-images.sh" "$bin" "$tag" || { echo "FAIL: the images do not build"; exit 1; }
for s in hardware-gateway perception kinematics orchestrator; do
  user=$(podman image inspect "designate-$s:$tag" --format '{{.Config.User}}')
  [[ $user == 10001:10001 ]] || fail "designate-$s runs as '$user', not the non-root designate user"
  podman image inspect "designate-$s:$tag" --format '{{.Config.Healthcheck}}' | grep -q designate-health \
    || fail "designate-$s has no health check"
done

mkdir -p "$work/config" "$work/state"
chown 10001:10001 "$work/state"
# Devices at half their real speed, so a sweep lasts long enough to kill perception during it.
printf 'hardware_gateway: {time_scale: 0.5}\n' > "$work/config/gateway.yaml"
printf 'orchestrator: {audit_db: /var/lib/designate/designations.db}\n' > "$work/config/orchestrator.yaml"
podman pod create --name "$pod" --network none > "$work/pod.log" 2>&1 \
  || { echo "FAIL: podman cannot create a pod here: $(cat "$work/pod.log")"; exit 1; }
# start NAME SERVICE [PODMAN_OPTION...] -- [SERVICE_ARG...]: one service container in the pod.
start() {
  local name=$1 service=$2; shift 2
  local options=()
  while (($# > 0)) && [[ $1 != -- ]]; do options+=("$1"); shift; done
  shift
  podman run -d --pod "$pod" --name "$pod-$name" -v "$work/config:/etc/designate:ro" "${options[@]}" \
    "designate-$service:$tag" "$@" > "$work/run.log" 2>&1 \
    || { fail "container $name does not start: $(cat "$work/run.log")"; return 1; }
}
healthy() { wait_healthy "$pod-$1"; }  # healthy NAME: the pod's container NAME.
start gw hardware-gateway -- --listen 127.0.0.1:50051 --config /etc/designate/gateway.yaml
start pe perception -- --listen 127.0.0.1:50052
start ki kinematics -- --listen 127.0.0.1:50053
start or orchestrator -v "$work/state:/var/lib/designate" -- --listen 127.0.0.1:50050 \
  --config /etc/designate/orchestrator.yaml
for name in gw pe ki or; do healthy $name || { echo "FAIL: the stack did not come up"; exit 1; }; done
user=$(podman top "$pod-or" user | tail -1 | awk '{print $1}')
[[ $user == designate ]] || fail "the orchestrator's process runs as '$user'"

# The host's own executables, inside the pod's network namespace: the pod's loopback only.
netns=$(pod_netns "$pod")
in_pod() { nsenter --net="$netns" "$@"; }
cli=(in_pod "$bin/designate-cli" --server 127.0.0.1:50050)

# A designation checked as the system test checks one (tests/services/system_test.cc).
in_pod env DESIGNATE_ORCHESTRATOR=127.0.0.1:50050 DESIGNATE_GATEWAY=127.0.0.1:50051 "$bin/system_test" \
  > "$work/system.txt" 2>&1 || fail "system test against the containers: $(tail -30 "$work/system.txt")"
"${cli[@]}" designate --camera mast_camera --pixel 440,560 --client container-cli -o "" > "$work/d1.txt" 2>&1 \
  || fail "designate-cli through the pod: $(cat "$work/d1.txt")"

# Perception killed mid-designation: UNAVAILABLE naming it, the arm unchanged; back after a restart.
in_pod "$bin/designate-cli" --server 127.0.0.1:50051 robot-state > "$work/before.txt"
"${cli[@]}" designate --camera mast_camera --pixel 700,420 --execute --client container-cli -o "" \
  > "$work/k.txt" 2> "$work/k.err" &
k=$!
for _ in $(seq 1500); do grep -q '^\[AIM' "$work/k.txt" && break; sleep 0.02; done
if grep -q '^\[AIM' "$work/k.txt"; then
  podman kill "$pod-pe" > /dev/null
  wait $k && fail "a designation went through with perception's container killed"
  grep -q "UNAVAILABLE: SCAN: perception" "$work/k.err" || fail "perception killed: $(cat "$work/k.err")"
  in_pod "$bin/designate-cli" --server 127.0.0.1:50051 robot-state > "$work/after.txt"
  diff <(grep arm_ "$work/before.txt") <(grep arm_ "$work/after.txt") > /dev/null \
    || fail "the arm moved after perception's container was killed"
else
  wait $k
  fail "the designation never reached AIM: $(cat "$work/k.txt" "$work/k.err")"
fi
podman start "$pod-pe" > /dev/null && healthy pe
# The restarted perception's empty map takes a new sweep and REFINE answers; the hand that
# system_test left over the red box may shadow it in that sweep, and then REFINE refuses ("click
# again") rather than guess (tests/services/executables_test.sh checks the same).
"${cli[@]}" designate --camera mast_camera --pixel 440,560 --client container-cli -o "" > "$work/d2.txt" 2>&1
grep -q "^\[SCAN.*into the map" "$work/d2.txt" || fail "no sweep after perception's container restarted: $(cat "$work/d2.txt")"
grep -Eq "^\[DONE|FAILED_PRECONDITION: REFINE: cannot tell the clicked surface" "$work/d2.txt" \
  || fail "designation after perception's container restarted: $(cat "$work/d2.txt")"

# The orchestrator's container restarted: the audit log on its volume keeps every designation.
"${cli[@]}" history --limit 100 > "$work/history_before.txt" 2>&1
podman restart -t 2 "$pod-or" > /dev/null && healthy or
"${cli[@]}" history --limit 100 > "$work/history_after.txt" 2>&1 || fail "history after the restart"
cmp -s "$work/history_before.txt" "$work/history_after.txt" \
  || fail "the audit log changed across the restart: $(diff "$work/history_before.txt" "$work/history_after.txt")"
[[ $(wc -l < "$work/history_after.txt") -ge 7 ]] || fail "the audit log lacks designations: $(cat "$work/history_after.txt")"
grep -q UNAVAILABLE "$work/history_after.txt" || fail "the audit log lacks the failed designation"

finish "four containers in a pod: healthy, non-root, designations checked, perception killed and back, audit log across a restart"
