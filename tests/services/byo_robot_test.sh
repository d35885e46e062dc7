#!/usr/bin/env bash
# Bring your own robot, as docs/bring_your_own_robot.md walks through it, for the UR5 and the
# Panda of ../shared with the example configs of docs/examples/bring_your_own (only made
# instant): a designation in the simulated scene from a fixed RGB-D camera, a recording of what
# that camera saw (designate-cli record), and the same designation on the replayed recording. No
# code and no URDF is changed.
# Usage: byo_robot_test.sh BIN_DIR EXAMPLES_DIR SHARED_DIR
set -u
bin=$1
examples=$2
shared=${DESIGNATE_SHARED_DIR:-$3}
if [[ ! -f $shared/robots/ur5.urdf || ! -f $shared/robots/franka_panda_franka_description.urdf ]]; then
  echo "skipped: bring-your-own-robot test (needs $shared/robots/ur5.urdf and the Panda, absent)"
  exit 0
fi
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
source "$(dirname "$0")/../support/start_server.sh"  # start EXE FLAGS...: sets pid, addr

readonly box_pixel=240,210   # the red box's top face (its top at z = 0.12 m in `world`).
readonly far_pixel=300,120   # the yellow capsule, beyond both arms' reach.
readonly base_z=0.15         # the examples' riser: world z of the arm base.

# designate ADDR PIXEL NAME: a plan-only designation; its output in $work/NAME.txt.
designate() {
  "$bin/designate-cli" --server "$1" designate --camera camera --pixel "$2" -o "" > "$work/$3.txt" 2>&1
}
# The refined POI's "x y z" (arm base frame) from a designation's output.
refined() { sed -n 's/^  refined POI *(\([^,]*\), \([^,]*\), \([^)]*\)).*/\1 \2 \3/p' "$work/$1.txt"; }

for robot in ur5:ur5.urdf panda:franka_panda_franka_description.urdf; do
  name=${robot%%:*}
  dir=$work/$name
  mkdir -p "$dir"
  cp "$examples/$name.yaml" "$examples/${name}_replay.yaml" "$dir/"
  cp "$shared/robots/${robot#*:}" "$dir/$name.urdf"
  sed -i 's/time_scale: 1\b/time_scale: 0/' "$dir/$name.yaml" "$dir/${name}_replay.yaml"
  sed -i 's/internal_listen: "127.0.0.1:50054"/internal_listen: "127.0.0.1:0"/' "$dir/$name.yaml"
  export DESIGNATE_STATE_DIR=$dir

  # Step 1: the simulated scene.
  start designate-allinone --config "$dir/$name.yaml" || continue
  sim=$addr
  designate "$sim" $box_pixel "$name-sim" || fail "$name: the box in the sim: $(cat "$work/$name-sim.txt")"
  read -r x y z <<< "$(refined "$name-sim")"
  awk -v z="${z:-9}" -v b=$base_z 'BEGIN { d = z + b - 0.12; exit !(d < 0.01 && d > -0.01) }' \
    || fail "$name: the box's top is at z 0.12, the refined POI at $z + $base_z"
  designate "$sim" $far_pixel "$name-far" && fail "$name: a click beyond reach designated"
  grep -q "OUT_OF_RANGE" "$work/$name-far.txt" || fail "$name: beyond reach: $(cat "$work/$name-far.txt")"
  "$bin/designate-cli" --server "$internal" record --camera camera --sensor depth_camera -o "$dir/scene.pcd" \
    > "$work/$name-record.txt" 2>&1 || fail "$name: record: $(cat "$work/$name-record.txt")"
  kill -TERM $pid; wait $pid 2>/dev/null

  # Step 2: the recording replayed, the same click.
  start designate-allinone --config "$dir/${name}_replay.yaml" || continue
  designate "$addr" $box_pixel "$name-replay" || fail "$name: the box replayed: $(cat "$work/$name-replay.txt")"
  read -r rx ry rz <<< "$(refined "$name-replay")"
  awk -v a="${x:-9} ${y:-9} ${z:-9}" -v b="${rx:-0} ${ry:-0} ${rz:-0}" 'BEGIN {
        split(a, p); split(b, q); d = sqrt((p[1]-q[1])^2 + (p[2]-q[2])^2 + (p[3]-q[3])^2)
        exit !(d < 0.005) }' || fail "$name: replayed POI ($rx, $ry, $rz), in the sim ($x, $y, $z)"
  grep -q "skipped: depth_camera already sees" "$work/$name-replay.txt" || fail "$name: the replay aimed"
  kill -TERM $pid; wait $pid 2>/dev/null
  echo "ok: $name designates the box in the sim (POI $x $y $z) and on its recording ($rx $ry $rz)"
done

if ((failures > 0)); then
  echo "$failures check(s) failed"
  exit 1
fi
