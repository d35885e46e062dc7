#!/usr/bin/env bash
# System test: every server executable starts as its own process on a loopback port, answers
# health and reflection (through designate-cli), stops cleanly on SIGTERM and SIGINT, and turns a
# bad flag or config into one line on stderr and exit code 2.
# Usage: executables_test.sh BIN_DIR SHARED_DIR
set -u
bin=$1
# The CLI with a long deadline: this test checks what the executables do, not how fast (under the
# sanitizers a simulated 1280x720 frame takes seconds to render, and the CLI's default deadline is
# 10 s); speed is the benchmarks' business.
cli_cmd=("$bin/designate-cli" --timeout-s 60)
shared=${DESIGNATE_SHARED_DIR:-$2}
# The checks that read ../shared (a real URDF and a recorded cloud) are skipped, saying so, when
# it is absent: a user who clones the project alone has none.
have_shared() { [[ -f $shared/robots/kinova_jaco_j2n6s300.urdf && -f $shared/clouds/milk.pcd ]]; }
have_shared || echo "skipped: the preloaded-arm and replay checks (need $shared/robots and $shared/clouds, absent)"
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

source "$(dirname "$0")/../support/start_server.sh"  # start EXE FLAGS...: sets pid, addr

# Waits for $pid to exit after a signal; fails unless it exits 0 within 5 s.
expect_clean_exit() {
  local exe=$1 signal=$2
  kill -"$signal" $pid
  for _ in $(seq 100); do
    kill -0 $pid 2>/dev/null || break
    sleep 0.05
  done
  if kill -0 $pid 2>/dev/null; then
    fail "$exe still running 5 s after SIG$signal"; kill -9 $pid
  fi
  wait $pid; local rc=$?
  [[ $rc -eq 0 ]] || fail "$exe exited $rc after SIG$signal"
  grep -q "received SIG$signal, shutting down" "$work/$exe.log" || fail "$exe did not log SIG$signal"
}

check_server() {
  local exe=$1 signal=$2; shift 2
  start "$exe" || return
  "${cli_cmd[@]}" --server "$addr" health > "$work/health.txt" 2>&1 || fail "$exe health: $(cat "$work/health.txt")"
  "${cli_cmd[@]}" --server "$addr" services > "$work/services.txt" 2>&1 || fail "$exe reflection: $(cat "$work/services.txt")"
  for service in "$@" grpc.health.v1.Health grpc.reflection.v1alpha.ServerReflection; do
    grep -qx "$service" "$work/services.txt" || fail "$exe does not list $service"
    [[ $service == grpc.* ]] && continue
    grep -q "^$service	SERVING$" "$work/health.txt" || fail "$exe: $service is not SERVING"
  done
  expect_clean_exit "$exe" "$signal"
  echo "ok: $exe at $addr (health, reflection, SIG$signal)"
}

check_server designate-hardware-gateway TERM designate.v1.HardwareGateway
check_server designate-perception INT designate.v1.Perception
check_server designate-kinematics TERM designate.v1.Kinematics
check_server designate-orchestrator TERM designate.v1.Orchestrator
check_server designate-allinone INT designate.v1.Orchestrator

# Roles: the all-in-one's OCU port serves the orchestrator alone; the internal services are
# reached in process, or on server.internal_listen when a maintenance tool needs them.
printf 'server: {internal_listen: "127.0.0.1:0"}\nhardware_gateway: {time_scale: 0}\norchestrator: {audit_db: "%s/roles.db"}\n' \
  "$work" > "$work/roles.yaml"
if start designate-allinone --config "$work/roles.yaml"; then
  "${cli_cmd[@]}" --server "$addr" services > "$work/services.txt" 2>&1
  for internal_service in HardwareGateway Perception Kinematics; do
    grep -q "designate.v1.$internal_service" "$work/services.txt" \
      && fail "the all-in-one's OCU port offers designate.v1.$internal_service"
  done
  "${cli_cmd[@]}" --server "$addr" robot-state > "$work/out.txt" 2>&1 \
    && fail "the OCU port moved or read the gateway: $(cat "$work/out.txt")"
  grep -q UNIMPLEMENTED "$work/out.txt" || fail "the gateway on the OCU port: $(cat "$work/out.txt")"
  "${cli_cmd[@]}" --server "$addr" load-robot --urdf /dev/null --tip x > "$work/out.txt" 2>&1
  grep -q UNIMPLEMENTED "$work/out.txt" || fail "LoadRobot on the OCU port: $(cat "$work/out.txt")"
  "${cli_cmd[@]}" --server "$addr" cameras > "$work/out.txt" 2>&1 || fail "cameras: $(cat "$work/out.txt")"
  [[ -n $internal ]] || fail "no 'internal services on' line: $(cat "$work/designate-allinone.log")"
  "${cli_cmd[@]}" --server "$internal" robot-state > "$work/out.txt" 2>&1 \
    || fail "robot-state on the internal port: $(cat "$work/out.txt")"
  "${cli_cmd[@]}" --server "$internal" services > "$work/services.txt" 2>&1
  grep -q "designate.v1.Orchestrator" "$work/services.txt" && fail "the internal port offers the orchestrator"
  expect_clean_exit designate-allinone TERM
  echo "ok: the all-in-one serves the orchestrator on its port and the rest apart"
fi

# Bad flags and config files: exit 2, exactly one line on stderr that names the problem.
expect_one_line_error() {
  local want=$1; shift
  "$@" > "$work/out.txt" 2> "$work/err.txt"; local rc=$?
  local lines; lines=$(wc -l < "$work/err.txt")
  [[ $rc -eq 2 ]] || fail "'$*' exited $rc, not 2"
  [[ $lines -eq 1 ]] || fail "'$*' printed $lines lines on stderr: $(cat "$work/err.txt")"
  grep -q -- "$want" "$work/err.txt" || fail "'$*' error does not mention '$want': $(cat "$work/err.txt")"
}
printf 'server:\n  lisen: 127.0.0.1:1\n' > "$work/typo.yaml"
printf 'server: [unclosed\n' > "$work/broken.yaml"
expect_one_line_error "--bogus" "$bin/designate-perception" --bogus
expect_one_line_error "nowhere.yaml" "$bin/designate-kinematics" --config "$work/nowhere.yaml"
expect_one_line_error "lisen" "$bin/designate-hardware-gateway" --config "$work/typo.yaml"
expect_one_line_error "broken.yaml" "$bin/designate-orchestrator" --config "$work/broken.yaml"
expect_one_line_error "not HOST:PORT" "$bin/designate-allinone" --listen 50050
expect_one_line_error "log level 'loud'" "$bin/designate-perception" --log-level loud
expect_one_line_error "gateway" "$bin/designate-kinematics" --gateway 127.0.0.1:1  # not a peer taker.

if have_shared; then
# Flags override the config file; the kinematics section preloads an arm.
cat > "$work/kinematics.yaml" <<YAML
server:
  listen: 127.0.0.1:1
  log_level: debug
kinematics:
  urdf_file: $shared/robots/kinova_jaco_j2n6s300.urdf
  base_link: j2n6s300_link_base
  tip_link: j2n6s300_end_effector
  pitch_method: 2
  pitch_value: 0.5
YAML
if start designate-kinematics --config "$work/kinematics.yaml"; then
  "${cli_cmd[@]}" --server "$addr" workspace > "$work/ws.txt" 2>&1 || fail "workspace: $(cat "$work/ws.txt")"
  grep -q "radius 1.0445 m" "$work/ws.txt" || fail "preloaded Jaco workspace: $(cat "$work/ws.txt")"
  # Step 9 end to end through the CLI: goal pose, IK, a collision-checked path.
  "${cli_cmd[@]}" --server "$addr" reach --poi 0.5,0.2,0.1 --current 0,2.9,1.3,4.2,1.4,0 \
    > "$work/reach.txt" 2>&1 || fail "reach: $(cat "$work/reach.txt")"
  grep -q "^path: [0-9]* trajectory points" "$work/reach.txt" || fail "reach printed no path: $(cat "$work/reach.txt")"
  expect_clean_exit designate-kinematics TERM
  echo "ok: config file with flag override and preloaded arm"
fi
fi

# The gateway: the default sim rig with no config file serves frames; a replay config serves a
# recorded cloud; a missing or malformed scene or replay file is one line naming it.
if start designate-hardware-gateway; then
  "${cli_cmd[@]}" --server "$addr" snapshot --camera mast_camera -o "$work/frame.jpg" > "$work/snap.txt" 2>&1 \
    || fail "snapshot: $(cat "$work/snap.txt")"
  grep -q "1280x720 frame of camera mast_camera" "$work/snap.txt" || fail "snapshot: $(cat "$work/snap.txt")"
  [[ $(head -c 2 "$work/frame.jpg" | od -An -tx1 | tr -d ' ') == ffd8 ]] || fail "snapshot is not a JPEG"
  "${cli_cmd[@]}" --server "$addr" snapshot --camera nose -o "$work/x.jpg" 2> "$work/err.txt" && fail "unknown camera"
  grep -q "NOT_FOUND: unknown camera 'nose'" "$work/err.txt" || fail "unknown camera: $(cat "$work/err.txt")"
  expect_clean_exit designate-hardware-gateway TERM
  echo "ok: gateway on the built-in sim rig, snapshot"
fi
if have_shared; then
cat > "$work/replay.yaml" <<YAML
hardware_gateway:
  robot: {urdf_file: $shared/robots/kinova_jaco_j2n6s300.urdf, arm_base_link: j2n6s300_link_base,
          arm_tip_link: j2n6s300_end_effector}
  arm: {id: arm, driver: sim}
  range_sensor: {id: kinect, driver: replay, frame_id: kinect, pcd_file: $shared/clouds/milk.pcd,
                 pose_frame: j2n6s300_link_base, xyz: [0.5, 0, 0.5]}
YAML
if start designate-hardware-gateway --config "$work/replay.yaml"; then
  "${cli_cmd[@]}" --server "$addr" robot-state > "$work/state.txt" 2>&1 || fail "replay state: $(cat "$work/state.txt")"
  grep -q "j2n6s300_joint_1" "$work/state.txt" || fail "replay state: $(cat "$work/state.txt")"
  expect_clean_exit designate-hardware-gateway TERM
  echo "ok: gateway on a replay config"
fi
fi
printf 'hardware_gateway:\n  scene: %s/no_scene.yaml\n' "$work" > "$work/noscene.yaml"
expect_one_line_error "no_scene.yaml" "$bin/designate-hardware-gateway" --config "$work/noscene.yaml"
printf 'objects: [{name: a, shape: cone, radius: 1}]\n' > "$work/cone.yaml"
printf 'hardware_gateway:\n  scene: cone.yaml\n' > "$work/badscene.yaml"
expect_one_line_error "cone.yaml: objects\[0\] 'a': unknown shape 'cone'" "$bin/designate-hardware-gateway" --config "$work/badscene.yaml"
if have_shared; then
printf 'not a cloud\n' > "$work/junk.pcd"
sed "s|$shared/clouds/milk.pcd|junk.pcd|" "$work/replay.yaml" > "$work/junkreplay.yaml"
expect_one_line_error "junk.pcd' is not a valid PCD file" "$bin/designate-hardware-gateway" --config "$work/junkreplay.yaml"
fi

# The orchestrator takes its peers' addresses as flags.
if start designate-orchestrator --gateway 127.0.0.1:1 --perception 127.0.0.1:2 --kinematics 127.0.0.1:3; then
  expect_clean_exit designate-orchestrator TERM
  echo "ok: orchestrator peer flags"
fi

# The four services as separate processes on loopback, the sim rig instant: designations through
# the orchestrator with the CLI, a peer killed mid-way, and the audit log across a kill -9.
printf 'hardware_gateway: {time_scale: 0}\n' > "$work/gateway.yaml"
# A long call timeout: the test checks function, not speed (a sanitizer build on a busy machine
# renders a frame in seconds).
printf 'orchestrator: {audit_db: %s/audit.db, call_timeout_s: 60}\n' "$work" > "$work/orchestrator.yaml"
stack_ok=1
start designate-hardware-gateway --config "$work/gateway.yaml" && gw_pid=$pid gw=$addr || stack_ok=0
start designate-perception --gateway "$gw" && pe_pid=$pid pe=$addr || stack_ok=0
start designate-kinematics && ki_pid=$pid ki=$addr || stack_ok=0
start_orchestrator() {
  start designate-orchestrator --config "$work/orchestrator.yaml" --gateway "$gw" --perception "$pe" --kinematics "$ki" \
    && or_pid=$pid or=$addr
}
if ((stack_ok)) && start_orchestrator; then
  cli=("${cli_cmd[@]}" --server "$or")
  "${cli[@]}" designate --camera mast_camera --pixel 440,560 --client sys-1 -o "$work/plan.png" > "$work/d1.txt" 2>&1 \
    || fail "plan-only designation: $(cat "$work/d1.txt")"
  for stage in RAY ESTIMATE AIM SCAN REFINE GOAL IK PLAN DONE; do
    grep -q "^\[$stage" "$work/d1.txt" || fail "plan-only designation printed no $stage stage: $(cat "$work/d1.txt")"
  done
  grep -q "not executed" "$work/d1.txt" || fail "plan-only designation executed: $(cat "$work/d1.txt")"
  [[ -s $work/plan.png ]] || fail "no annotated image"
  "${cli[@]}" snapshot --camera mast_camera -o "$work/relayed.jpg" > "$work/snap.txt" 2>&1 \
    && [[ -s $work/relayed.jpg ]] || fail "snapshot through the orchestrator: $(cat "$work/snap.txt")"
  "${cli[@]}" designate --camera nose --pixel 1,1 > /dev/null 2> "$work/err.txt" && fail "unknown camera designated"
  grep -q "NOT_FOUND: gateway: unknown camera 'nose'" "$work/err.txt" || fail "unknown camera: $(cat "$work/err.txt")"
  "${cli[@]}" designate --camera mast_camera --pixel 99999,1 > /dev/null 2> "$work/err.txt" && fail "pixel outside designated"
  grep -q "INVALID_ARGUMENT: RAY: perception" "$work/err.txt" || fail "pixel outside: $(cat "$work/err.txt")"
  # Ground truth (tests/services/system_test.cc): refined POIs on the scene's objects within 2 cm,
  # plan-only leaves the arm, FK after execute within 1 cm of the goal.
  DESIGNATE_ORCHESTRATOR=$or DESIGNATE_GATEWAY=$gw "$bin/system_test" > "$work/system.txt" 2>&1 \
    || fail "system_test against the four processes: $(cat "$work/system.txt")"
  # Perception goes down: UNAVAILABLE naming it, nothing moves; after a restart the next one works.
  "${cli_cmd[@]}" --server "$gw" robot-state > "$work/before.txt"
  kill -9 $pe_pid; wait $pe_pid 2>/dev/null
  "${cli[@]}" designate --camera mast_camera --pixel 440,560 --execute -o "" > /dev/null 2> "$work/err.txt" \
    && fail "designation without perception succeeded"
  grep -q "UNAVAILABLE: RAY: perception" "$work/err.txt" || fail "perception down: $(cat "$work/err.txt")"
  "${cli_cmd[@]}" --server "$gw" robot-state > "$work/after.txt"
  diff <(grep arm_ "$work/before.txt") <(grep arm_ "$work/after.txt") > /dev/null || fail "the arm moved without perception"
  LISTEN=$pe start designate-perception --gateway "$gw" && pe_pid=$pid
  # The restarted perception serves the whole pipeline again: the sweep goes into its new map and
  # REFINE answers. (system_test left the hand over the red box, whose shadow may leave a hole in
  # the new sweep's points there: then REFINE refuses, "click again", rather than guess.)
  "${cli[@]}" designate --camera mast_camera --pixel 440,560 --execute -o "" > "$work/d2.txt" 2>&1
  grep -q "^\[SCAN.*into the map" "$work/d2.txt" || fail "no sweep after perception restarted: $(cat "$work/d2.txt")"
  grep -Eq "executed|FAILED_PRECONDITION: REFINE: cannot tell the clicked surface" "$work/d2.txt" \
    || fail "designation after perception restarted: $(cat "$work/d2.txt")"
  # The gateway restarted between two designations: the orchestrator follows the new one's robot
  # state again (the joint history the camera poses come from), on the new one's clock.
  followed=$(grep -c "following the gateway's robot state" "$work/designate-orchestrator.log")
  kill -9 $gw_pid; wait $gw_pid 2>/dev/null
  LISTEN=$gw start designate-hardware-gateway --config "$work/gateway.yaml" && gw_pid=$pid
  "${cli[@]}" designate --camera mast_camera --pixel 440,560 -o "" > "$work/dg.txt" 2>&1
  grep -q "^\[RAY" "$work/dg.txt" || fail "designation after the gateway restarted: $(cat "$work/dg.txt")"
  sleep 0.5
  [[ $(grep -c "following the gateway's robot state" "$work/designate-orchestrator.log") -gt $followed ]] \
    || fail "the orchestrator did not follow the restarted gateway: $(tail -5 "$work/designate-orchestrator.log")"
  # Kinematics restarted between two designations (no call saw it down): the orchestrator loads
  # the arm into the new one instead of failing every GOAL with "no robot loaded" (the soak found it).
  kill -9 $ki_pid; wait $ki_pid 2>/dev/null
  LISTEN=$ki start designate-kinematics && ki_pid=$pid
  "${cli[@]}" designate --camera mast_camera --pixel 440,560 -o "" > "$work/d3.txt" 2>&1
  grep -q "no robot loaded" "$work/d3.txt" && fail "after kinematics restarted: $(cat "$work/d3.txt")"
  "${cli_cmd[@]}" --server "$ki" workspace > "$work/ws3.txt" 2>&1 \
    || fail "the restarted kinematics holds no arm after a designation: $(cat "$work/ws3.txt")"
  # kill -9 the orchestrator: the audit log keeps every designation above.
  "${cli[@]}" history --limit 100 > "$work/history_before.txt" 2>&1 || fail "history: $(cat "$work/history_before.txt")"
  kill -9 $or_pid; wait $or_pid 2>/dev/null
  if start_orchestrator; then
    "${cli_cmd[@]}" --server "$or" history --limit 100 > "$work/history.txt" 2>&1 || fail "history: $(cat "$work/history.txt")"
    [[ $(wc -l < "$work/history.txt") -eq 11 ]] || fail "audit log after kill -9 (5 system_test + 6 here): $(cat "$work/history.txt")"
    cmp -s "$work/history_before.txt" "$work/history.txt" || fail "the audit log changed across kill -9"
    grep -q "UNAVAILABLE" "$work/history.txt" || fail "audit log lacks the failed designation: $(cat "$work/history.txt")"
    kill -TERM $or_pid; wait $or_pid 2>/dev/null
  fi
  kill -TERM $gw_pid $pe_pid $ki_pid; wait $gw_pid $pe_pid $ki_pid 2>/dev/null
  echo "ok: designations through four processes, perception down and back, audit log across kill -9"
fi

# The internal services on Unix sockets, the plaintext way to keep them off every network
# (docs/deploy.md "Roles"): a designation through them, each socket 0660 in a directory of its
# own, no roles warning, a killed gateway's stale socket taken over by its restart, a live one
# refused, and every socket removed at a clean exit.
socks="$work/sockets"; mkdir -m 700 "$socks"
ux_ok=1
LISTEN="unix:$socks/gateway.sock" start designate-hardware-gateway --config "$work/gateway.yaml" \
  && ugw_pid=$pid || ux_ok=0
LISTEN="unix:$socks/perception.sock" start designate-perception --gateway "unix:$socks/gateway.sock" \
  && upe_pid=$pid || ux_ok=0
LISTEN="unix:$socks/kinematics.sock" start designate-kinematics && uki_pid=$pid || ux_ok=0
printf 'orchestrator: {audit_db: %s/ux_audit.db, call_timeout_s: 60}\n' "$work" > "$work/ux_orchestrator.yaml"
if ((ux_ok)) && start designate-orchestrator --config "$work/ux_orchestrator.yaml" \
    --gateway "unix:$socks/gateway.sock" --perception "unix:$socks/perception.sock" \
    --kinematics "unix:$socks/kinematics.sock"; then
  uor_pid=$pid uor=$addr
  for name in gateway perception kinematics; do
    [[ $(stat -c %a "$socks/$name.sock") == 660 ]] || fail "$name.sock is $(stat -c %a "$socks/$name.sock"), not 660"
    grep -q "in plaintext" "$work/designate-$name.log" && fail "$name warned of plaintext on its socket"
  done
  "${cli_cmd[@]}" --server "$uor" designate --camera mast_camera --pixel 440,560 -o "" > "$work/ux1.txt" 2>&1 \
    || fail "designation over Unix sockets: $(cat "$work/ux1.txt")"
  grep -q "^\[PLAN" "$work/ux1.txt" || fail "no PLAN over Unix sockets: $(cat "$work/ux1.txt")"
  kill -9 $ugw_pid; wait $ugw_pid 2>/dev/null
  [[ -S $socks/gateway.sock ]] || fail "kill -9 left no stale socket to test with"
  LISTEN="unix:$socks/gateway.sock" start designate-hardware-gateway --config "$work/gateway.yaml" && ugw_pid=$pid
  "$bin/designate-hardware-gateway" --listen "unix:$socks/gateway.sock" > "$work/ux_second.txt" 2>&1 \
    && fail "a second gateway started on a live socket"
  grep -q "a server is listening there" "$work/ux_second.txt" || fail "second gateway: $(cat "$work/ux_second.txt")"
  "${cli_cmd[@]}" --server "$uor" designate --camera mast_camera --pixel 440,560 -o "" > "$work/ux2.txt" 2>&1 \
    || fail "designation after the gateway restarted on its socket: $(cat "$work/ux2.txt")"
  kill -TERM $uor_pid $ugw_pid $upe_pid $uki_pid; wait $uor_pid $ugw_pid $upe_pid $uki_pid 2>/dev/null
  left=$(ls "$socks")
  [[ -z $left ]] || fail "sockets left after a clean exit: $left"
  echo "ok: the internal services over Unix sockets (0660, stale socket replaced, removed at exit)"
fi

# Mid-designation faults need time to happen in: a second stack whose devices run at half their
# real speed (the sweep lasts about half a second, the move a few seconds), sharing kinematics.
wait_line() {  # waits up to 30 s for file $1 to hold a line starting with $2.
  for _ in $(seq 1500); do grep -q "^$2" "$1" && return 0; sleep 0.02; done
  return 1
}
# Run on the swept lidar and on a fixed depth camera (variant rgbd_mast).
for variant in lidar_ptu rgbd_mast; do
printf 'hardware_gateway: {time_scale: 0.5, variant: %s}\n' $variant > "$work/rt_gateway.yaml"
printf 'orchestrator: {audit_db: %s/rt_audit_%s.db}\n' "$work" $variant > "$work/rt_orchestrator.yaml"
rt_ok=1
start designate-kinematics && ki_pid=$pid ki=$addr || rt_ok=0
start designate-hardware-gateway --config "$work/rt_gateway.yaml" && gw_pid=$pid gw=$addr || rt_ok=0
start designate-perception --gateway "$gw" && pe_pid=$pid pe=$addr || rt_ok=0
if ((rt_ok)) && start designate-orchestrator --config "$work/rt_orchestrator.yaml" --gateway "$gw" --perception "$pe" \
     --kinematics "$ki"; then
  or_pid=$pid or=$addr
  cli=("${cli_cmd[@]}" --server "$or")
  # Perception killed while the sensor sweeps: UNAVAILABLE naming perception, the arm never moves.
  # (A depth camera's frame takes 17 ms here: the kill may land at SCAN or at the next call.)
  "${cli_cmd[@]}" --server "$gw" robot-state > "$work/before.txt"
  "${cli[@]}" designate --camera mast_camera --pixel 440,560 --execute --client sys-k -o "" > "$work/k.txt" 2> "$work/k.err" &
  k_pid=$!
  if wait_line "$work/k.txt" "\[AIM"; then
    kill -9 $pe_pid; wait $pe_pid 2>/dev/null
    wait $k_pid && fail "a designation went through with perception killed mid-sweep: $(cat "$work/k.txt")"
    grep -Eq "UNAVAILABLE: (SCAN|REFINE|PLAN): perception" "$work/k.err" \
      || fail "$variant: perception killed mid-designation: $(cat "$work/k.err")"
    "${cli_cmd[@]}" --server "$gw" robot-state > "$work/after.txt"
    diff <(grep arm_ "$work/before.txt") <(grep arm_ "$work/after.txt") > /dev/null \
      || fail "$variant: the arm moved after perception was killed mid-designation"
  else
    fail "the designation never reached AIM: $(cat "$work/k.txt" "$work/k.err")"; wait $k_pid
  fi
  LISTEN=$pe start designate-perception --gateway "$gw" && pe_pid=$pid
  # Two clients execute at once: the first holds the arm, the second is refused naming it.
  "${cli[@]}" designate --camera mast_camera --pixel 440,560 --execute --client ocu-a -o "" > "$work/a.txt" 2>&1 &
  a_pid=$!
  if wait_line "$work/a.txt" "\[RAY"; then
    "${cli[@]}" designate --camera mast_camera --pixel 440,560 --execute --client ocu-b -o "" > /dev/null 2> "$work/b.err" \
      && fail "two clients executed at once"
    grep -q "FAILED_PRECONDITION: .*held by client 'ocu-a'" "$work/b.err" || fail "second client: $(cat "$work/b.err")"
  else
    fail "the first client's designation never started: $(cat "$work/a.txt")"
  fi
  wait $a_pid || fail "the first client's execution failed: $(cat "$work/a.txt")"
  grep -q "executed" "$work/a.txt" || fail "the first client did not move: $(cat "$work/a.txt")"
  kill -TERM $or_pid $gw_pid $pe_pid $ki_pid; wait $or_pid $gw_pid $pe_pid $ki_pid 2>/dev/null
  echo "ok: $variant: perception killed mid-designation (nothing moved, recovered), two clients at once (exactly one moved)"
fi
done

# The configuration files deploy/ ships (compose, Kubernetes) are accepted by the executables.
deploy_config=$(dirname "$0")/../../deploy/config
sed "s|/var/lib/designate/|$work/|" "$deploy_config/orchestrator.yaml" > "$work/deploy_orchestrator.yaml"
for pair in hardware-gateway:$deploy_config/gateway.yaml perception:$deploy_config/perception.yaml \
            orchestrator:$work/deploy_orchestrator.yaml; do
  exe=designate-${pair%%:*}
  if start "$exe" --config "${pair#*:}"; then
    kill -TERM $pid; wait $pid 2>/dev/null
  fi
done
echo "ok: deploy/config files"

# A port already in use: exit 1 with one line.
if start designate-perception; then
  "$bin/designate-kinematics" --listen "$addr" 2> "$work/err.txt"; rc=$?
  [[ $rc -eq 1 && $(wc -l < "$work/err.txt") -eq 1 ]] || fail "port in use: rc $rc, $(cat "$work/err.txt")"
  grep -q "cannot listen on $addr" "$work/err.txt" || fail "port in use message: $(cat "$work/err.txt")"
  expect_clean_exit designate-perception TERM
  echo "ok: port in use"
fi

if ((failures > 0)); then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all executable checks passed"
