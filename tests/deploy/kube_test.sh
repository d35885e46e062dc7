#!/usr/bin/env bash
# The Kubernetes manifests run for real: deploy/k8s's two fleet overlays (robot-a, robot-b) rendered
# by kustomize (kubectl kustomize, Debian's kubernetes-client) and played with `podman kube play`,
# each robot one pod whose network is its own loopback (--network none). The test runs every
# readiness probe the render declares, inside its container as the kubelet would (podman runs none
# of them), then puts a fleet file in front of the two: designate-cli reaches each pod's
# orchestrator through a relay on the host's loopback that enters the pod's network namespace
# (socat + nsenter), so every packet stays on a loopback. One CLI designates on each robot in turn;
# each robot's audit log holds its own designation only.
# Fails with the reason, never skips, when containers cannot run here.
# Usage: kube_test.sh BIN_DIR DEPLOY_DIR
set -u
bin=$(cd "$1" && pwd)
deploy=$(cd "$2" && pwd)
source "$(dirname "${BASH_SOURCE[0]}")/pod_lib.sh"
tag=ctest-kube-$$
work=$(mktemp -d)
robots=(robot-a robot-b)
services=(hardware-gateway perception kinematics orchestrator)
relays=()
cleanup() {
  for pid in "${relays[@]}"; do kill "$pid" 2> /dev/null; done
  for r in "${robots[@]}"; do
    [[ -f $work/$r.yaml ]] && podman kube play --down "$work/$r.yaml" > /dev/null 2>&1
  done
  # The claim's volume and the ConfigMap's, which kube play --down leaves.
  podman volume ls -q | grep "^ctest-$$-" | xargs -r podman volume rm -f > /dev/null 2>&1
  for s in "${services[@]}"; do podman rmi -f "designate-$s:$tag" > /dev/null 2>&1; done
  rm -rf "$work"
}
trap cleanup EXIT

"$deploy/setup-podman.sh" || { echo "FAIL: podman cannot be set up here (deploy/setup-podman.sh)"; exit 1; }
for tool in kubectl socat; do
  command -v $tool > /dev/null || { echo "FAIL: no $tool (deploy/setup-podman.sh installs it)"; exit 1; }
done
"$deploy/build-images.sh" "$bin" "$tag" > "$work/images.log" 2>&1 \
  || { echo "FAIL: the images do not build: $(cat "$work/images.log")"; exit 1; }

# Each fleet overlay as written, under this test's names (so no volume of the machine's is reused)
# and images.
for r in "${robots[@]}"; do
  mkdir -p "$work/overlay-$r"
  {
    echo "apiVersion: kustomize.config.k8s.io/v1beta1"
    echo "kind: Kustomization"
    echo "namePrefix: ctest-$$-"
    echo "bases: [$(realpath --relative-to="$work/overlay-$r" "$deploy/k8s/fleet/$r")]"  # kustomize 2 and 5
    echo "images:"
    for s in "${services[@]}"; do echo "  - {name: localhost/designate-$s, newTag: $tag}"; done
  } > "$work/overlay-$r/kustomization.yaml"
  kubectl kustomize "$work/overlay-$r" > "$work/$r.yaml" 2> "$work/render.log" \
    || { echo "FAIL: kustomize cannot render $r: $(cat "$work/render.log")"; exit 1; }
  podman kube play --network none "$work/$r.yaml" > "$work/play-$r.log" 2>&1 \
    || { echo "FAIL: podman kube play $r: $(grep -v level= "$work/play-$r.log")"; exit 1; }
done

# probes RENDER: "CONTAINER<TAB>COMMAND..." for every readiness probe, the way the kubelet runs it:
# an exec probe's command; a gRPC probe as grpc.health.v1 on its port (designate-health). kube play
# names a Deployment's containers POD-pod-0-CONTAINER.
probes() {
  /usr/bin/python3 - "$1" <<'PY'
import sys, yaml
for doc in yaml.safe_load_all(open(sys.argv[1])):
    if not doc or doc.get("kind") != "Deployment":
        continue
    for c in doc["spec"]["template"]["spec"]["containers"]:
        probe = c.get("readinessProbe") or {}
        if "exec" in probe:
            command = " ".join(probe["exec"]["command"])
        elif "grpc" in probe:
            command = f"/usr/local/bin/designate-health --server 127.0.0.1:{probe['grpc']['port']}"
        else:
            command = f"UNKNOWN {list(probe)}" if probe else "NONE"
        print(f"{doc['metadata']['name']}-pod-0-{c['name']}\t{command}")
PY
}
for r in "${robots[@]}"; do
  probes "$work/$r.yaml" > "$work/probes-$r.txt" || { echo "FAIL: cannot read $r's render"; exit 1; }
  [[ $(wc -l < "$work/probes-$r.txt") -eq 4 ]] || fail "$r: not four containers: $(cat "$work/probes-$r.txt")"
  while IFS=$'\t' read -r container probe; do
    [[ $probe == NONE || $probe == UNKNOWN* ]] && { fail "$container has no readiness probe designate can run ($probe)"; continue; }
    read -ra command <<< "$probe"
    ready=0
    for _ in $(seq 60); do
      podman exec "$container" "${command[@]}" > /dev/null 2>&1 && { ready=1; break; }
      sleep 0.5
    done
    ((ready)) || fail "$container never ready ($probe): $(podman logs --tail 5 "$container" 2>&1)"
  done < "$work/probes-$r.txt"
done
((failures == 0)) || { echo "FAIL: the robots did not come up"; exit 1; }

# The fleet's radio link: host loopback -> each pod's loopback.
free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
echo "robots:" > "$work/fleet.yaml"
for r in "${robots[@]}"; do
  netns=$(pod_netns "ctest-$$-$r-designate-pod-0") || { echo "FAIL: no pod for $r"; exit 1; }
  port=$(free_port)
  socat "TCP4-LISTEN:$port,bind=127.0.0.1,reuseaddr,fork" \
    "EXEC:nsenter --net=$netns socat STDIO TCP4\:127.0.0.1\:50050" 2> "$work/relay-$r.log" &
  relays+=($!)
  echo "  - {name: $r, orchestrator: \"127.0.0.1:$port\"}" >> "$work/fleet.yaml"
done
cli=("$bin/designate-cli" --fleet "$work/fleet.yaml" --timeout-s 5)
for _ in $(seq 50); do "${cli[@]}" robots > "$work/robots.txt" 2>&1 && break; sleep 0.2; done
for r in "${robots[@]}"; do
  grep -Eq "^$r.*up.*cameras mast_camera" "$work/robots.txt" || fail "$r not up: $(cat "$work/robots.txt")"
done

# One OCU, each robot in turn; each audit log holds its own designation.
for r in "${robots[@]}"; do
  "${cli[@]}" --robot "$r" designate --camera mast_camera --pixel 440,560 --execute --client "kube-ocu-$r" \
    -o "" > "$work/d-$r.txt" 2>&1 || fail "designate on $r: $(cat "$work/d-$r.txt")"
  grep -q '^\[DONE' "$work/d-$r.txt" || fail "$r's designation did not end DONE: $(cat "$work/d-$r.txt")"
done
for r in "${robots[@]}"; do
  "${cli[@]}" --robot "$r" history > "$work/h-$r.txt" 2>&1 || fail "history on $r: $(cat "$work/h-$r.txt")"
  [[ $(grep -c "kube-ocu-" "$work/h-$r.txt") -eq 1 ]] && grep -q "kube-ocu-$r" "$work/h-$r.txt" \
    || fail "$r's audit log: $(cat "$work/h-$r.txt")"
done

finish "deploy/k8s's two fleet overlays rendered by kustomize and played by podman: every readiness probe passed, one fleet file designated on each robot"
