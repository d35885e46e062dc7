#!/usr/bin/env bash
# Builds the four service images with no registry at all: from this checkout's built executables
# and the shared libraries they need (collect-rootfs.sh), `podman build` FROM scratch. Each image
# runs as the non-root user designate, exposes its one port, and checks its health with
# designate-health (grpc.health.v1).
#   deploy/build-images.sh [BIN_DIR] [TAG]        (defaults: build/bin, latest)
# Images: designate-hardware-gateway, designate-perception, designate-kinematics,
# designate-orchestrator. Build first (cmake --build build), and run deploy/setup-podman.sh once.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bin=$(cd "${1:-$root/build/bin}" && pwd)
tag=${2:-latest}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

declare -A port=([hardware-gateway]=50051 [perception]=50052 [kinematics]=50053 [orchestrator]=50050)
for service in hardware-gateway perception kinematics orchestrator; do
  ctx=$work/$service
  "$root/deploy/collect-rootfs.sh" "$ctx/rootfs" "$bin/designate-$service" "$bin/designate-health"
  sed -e "s/@SERVICE@/$service/g" -e "s/@PORT@/${port[$service]}/g" \
    "$root/deploy/containers/runtime.Containerfile.in" > "$ctx/Containerfile"
  podman build --quiet --format docker --tag "designate-$service:$tag" --file "$ctx/Containerfile" "$ctx" > /dev/null
  echo "built designate-$service:$tag ($(du -sh "$ctx/rootfs" | cut -f1), port ${port[$service]})"
done
