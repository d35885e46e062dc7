#!/usr/bin/env bash
# Makes podman usable for designate's images on this kind of machine (Debian bookworm, root,
# cgroup v1 hybrid): installs podman, runc, podman-compose, kubectl and socat when missing, and writes the engine
# settings the defaults get wrong here (crun fails: use runc; the systemd cgroup manager is not
# there: use cgroupfs; the default ulimits are refused: none). Idempotent; needs root.
set -euo pipefail

need=()
command -v podman > /dev/null || need+=(podman)
command -v runc > /dev/null || need+=(runc)
command -v podman-compose > /dev/null || need+=(podman-compose)  # tests/deploy/compose_test.sh
command -v kubectl > /dev/null || need+=(kubernetes-client)      # kustomize, tests/deploy/kube_test.sh
command -v socat > /dev/null || need+=(socat)                    # kube_test.sh's loopback relay
command -v catatonit > /dev/null || [[ -x /usr/libexec/podman/catatonit ]] || need+=(catatonit)  # pods' pause image
if ((${#need[@]} > 0)); then
  [[ $(id -u) -eq 0 ]] || { echo "setup-podman: need root to install ${need[*]}" >&2; exit 1; }
  echo "setup-podman: installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  log=$(mktemp)
  if ! { apt-get update -qq && apt-get install -y -qq --no-install-recommends "${need[@]}"; } > "$log" 2>&1; then
    tail -n 20 "$log" >&2
    echo "setup-podman: apt-get failed (full log: $log)" >&2
    exit 1
  fi
  rm -f "$log"
fi

conf=/etc/containers/containers.conf
marker="# written by designate deploy/setup-podman.sh"
if [[ -f $conf ]] && ! grep -q "$marker" "$conf"; then
  # Someone else's settings: keep them, but say what designate needs if they differ.
  grep -q 'default_ulimits *= *\[\]' "$conf" && grep -q 'runtime *= *"runc"' "$conf" \
    && grep -q 'cgroup_manager *= *"cgroupfs"' "$conf" \
    || echo "setup-podman: $conf exists; designate needs [containers] default_ulimits = [] and [engine] runtime = \"runc\", cgroup_manager = \"cgroupfs\"" >&2
else
  mkdir -p /etc/containers
  cat > "$conf" <<CONF
$marker
[containers]
default_ulimits = []

[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
CONF
fi
podman info --format '{{.Host.OCIRuntime.Name}} {{.Host.CgroupManager}}' > /dev/null
