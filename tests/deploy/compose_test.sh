#!/usr/bin/env bash
# deploy/compose.yaml brought up with podman-compose (Debian's, 1.0.3), designated through, taken
# down and up again (the audit log's volume kept), and torn down. Everything the compose file says
# is used as written (its images, commands, configuration mounts, volume, restart policy, order)
# but the network: the containers join one podman pod whose network is its loopback only
# (--network none), where the services' names resolve to 127.0.0.1 (an /etc/hosts mounted into
# each: podman gives a pod's --add-host to its infra container only), so nothing leaves the pod.
# The host's designate-cli runs inside the pod's network namespace (nsenter).
#
# podman-compose 1.0.3 gives every container its project's bridge network and its published
# ports, which podman refuses inside a pod; a podman wrapper (--podman-path) puts each container in
# the pod instead and answers that the project's network exists, so none is created.
# Fails with the reason, never skips, when containers cannot run here.
# Usage: compose_test.sh BIN_DIR DEPLOY_DIR
set -u
bin=$(cd "$1" && pwd)
deploy=$(cd "$2" && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/pod_lib.sh"
tag=ctest-compose-$$
project=designate-compose-$$
pod=$project-pod
work=$(mktemp -d)
services=(hardware-gateway perception kinematics orchestrator)
compose() {
  podman-compose --podman-path "$work/podman" -p "$project" -f "$deploy/compose.yaml" \
    -f "$work/override.yaml" "$@" > "$work/compose.log" 2>&1
}
cleanup() {
  compose down > /dev/null 2>&1
  podman pod rm -f "$pod" > /dev/null 2>&1
  podman volume rm -f "${project}_audit" > /dev/null 2>&1
  for s in "${services[@]}"; do podman rmi -f "designate-$s:$tag" > /dev/null 2>&1; done
  rm -rf "$work"
}
trap cleanup EXIT

"$deploy/setup-podman.sh" || { echo "FAIL: podman cannot be set up here (deploy/setup-podman.sh)"; exit 1; }
command -v podman-compose > /dev/null || { echo "FAIL: no podman-compose (deploy/setup-podman.sh installs it)"; exit 1; }
"$deploy/build-images.sh" "$bin" "$tag" > "$work/images.log" 2>&1 \
  || { echo "FAIL: the images do not build: $(cat "$work/images.log")"; exit 1; }

# The compose file's own images, at this test's tag.
{
  echo "services:"
  for s in gateway:hardware-gateway perception:perception kinematics:kinematics orchestrator:orchestrator; do
    echo "  ${s%%:*}: {image: \"localhost/designate-${s#*:}:$tag\"}"
  done
} > "$work/override.yaml"
cat > "$work/podman" <<WRAPPER
#!/usr/bin/env bash
# run and create: into the pod, without the project's network, its aliases or published ports.
if [[ \$1 == run || \$1 == create ]]; then
  args=("\$1" "--pod=$pod" -v "$work/hosts:/etc/hosts:ro"); shift
  while ((\$# > 0)); do
    case \$1 in
      --net|--network-alias|-p) shift 2 ;;
      *) args+=("\$1"); shift ;;
    esac
  done
  exec podman "\${args[@]}"
fi
[[ \$1 == network && \$2 == exists ]] && exit 0
exec podman "\$@"
WRAPPER
chmod +x "$work/podman"

printf '127.0.0.1 localhost gateway perception kinematics orchestrator\n' > "$work/hosts"
podman pod create --name "$pod" --network none > "$work/pod.log" 2>&1 \
  || { echo "FAIL: podman cannot create a pod here: $(cat "$work/pod.log")"; exit 1; }
up() {
  compose up -d || { fail "podman-compose up: $(tail -20 "$work/compose.log")"; return 1; }
  for s in gateway perception kinematics orchestrator; do
    wait_healthy "${project}_${s}_1" || return 1
  done
}
up || { echo "FAIL: the compose stack did not come up"; exit 1; }
podman network exists "${project}_default" && fail "podman-compose made a network: ${project}_default"

netns=$(pod_netns "$pod")
cli=(nsenter --net="$netns" "$bin/designate-cli" --server 127.0.0.1:50050)
"${cli[@]}" designate --camera mast_camera --pixel 440,560 --execute --client compose-cli -o "" \
  > "$work/d1.txt" 2>&1 || fail "designate through compose: $(cat "$work/d1.txt")"
grep -q '^\[DONE' "$work/d1.txt" || fail "the designation did not end DONE: $(cat "$work/d1.txt")"
grep -q 'of arm motion, executed' "$work/d1.txt" || fail "the arm did not move: $(cat "$work/d1.txt")"
"${cli[@]}" history --limit 10 > "$work/history_before.txt" 2>&1 || fail "history: $(cat "$work/history_before.txt")"
grep -q compose-cli "$work/history_before.txt" || fail "the audit log lacks the designation: $(cat "$work/history_before.txt")"

# Down and up again: the audit log lives on the compose file's volume.
compose down || fail "podman-compose down: $(tail -20 "$work/compose.log")"
[[ -z $(podman ps -a --filter "label=io.podman.compose.project=$project" -q) ]] \
  || fail "containers left after podman-compose down"
up || { echo "FAIL: the compose stack did not come up again"; exit 1; }
"${cli[@]}" history --limit 10 > "$work/history_after.txt" 2>&1 || fail "history after up: $(cat "$work/history_after.txt")"
cmp -s "$work/history_before.txt" "$work/history_after.txt" \
  || fail "the audit log changed across down and up: $(diff "$work/history_before.txt" "$work/history_after.txt")"

finish "deploy/compose.yaml up with podman-compose in a loopback-only pod: healthy, a designation executed, the audit log kept across down and up"
