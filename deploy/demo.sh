#!/usr/bin/env bash
# README command 1: set up, build, and run the main job on the simulated robot.
#   ./deploy/demo.sh
# The Designate pipeline (click a pixel, the arm moves) is built issue by issue; until it lands this
# runs what exists: the all-in-one server, its health and reflection, and step 9 of the pipeline
# on the paper's arm (the Kinova Jaco 6-DoF from ../shared/robots): its workspace sphere, the goal
# pose for a point in front of it, every IK solution, and a collision-checked path to the nearest.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

./deploy/install-deps.sh
echo "== building (first build takes a few minutes on 2 cores) =="
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo > build.configure.log 2>&1 || { cat build.configure.log; exit 1; }
cmake --build build -j"$(nproc 2>/dev/null || echo 2)" > build/demo-build.log 2>&1 || { tail -40 build/demo-build.log; exit 1; }

port=${DESIGNATE_DEMO_PORT:-50050}
address=127.0.0.1:$port
shared=${DESIGNATE_SHARED_DIR:-$root/../shared}
log=$(mktemp)
echo "== starting designate-allinone on $address =="
build/bin/designate-allinone --listen "$address" > "$log" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null; wait $server 2>/dev/null; rm -f "$log"' EXIT
for _ in $(seq 100); do
  grep -q "serving on" "$log" && break
  kill -0 $server 2>/dev/null || { cat "$log"; exit 1; }
  sleep 0.1
done

cli=(build/bin/designate-cli --server "$address")
echo "== services (server reflection; grpcurl -plaintext $address list shows the same) =="
"${cli[@]}" services
echo "== health (grpc.health.v1) =="
"${cli[@]}" health
echo "== the paper's arm: Kinova Jaco 6-DoF, reaching from 0.5 m up its base axis (pitch method 2) =="
"${cli[@]}" load-robot --urdf "$shared/robots/kinova_jaco_j2n6s300.urdf" \
  --base j2n6s300_link_base --tip j2n6s300_end_effector --aim-height 0.5
echo "== step 9: goal pose, IK and a collision-checked path to a point 0.5 m out, 0.2 m left =="
"${cli[@]}" reach --poi 0.5,0.2,0.1 --current 0,2.9,1.3,4.2,1.4,0
echo "== stopping =="
kill -INT $server
wait $server
trap - EXIT
rm -f "$log"
echo "demo done. Not built yet: the simulated rig, perception and the Designate RPC (see docs/status.md)."
