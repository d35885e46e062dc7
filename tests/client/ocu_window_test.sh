#!/usr/bin/env bash
# designate-ocu in a real window: an X server (Xvfb), the all-in-one server on the simulated rig,
# and xdotool as the operator. Clicks the red box, checks the plan lands at the clicked pixel in
# the audit log and on screen, executes it with a key, stops and resumes with keys, and quits.
# Fails (never skips) when Xvfb or xdotool is missing: deploy/install-deps.sh installs them.
# Usage: ocu_window_test.sh BIN_DIR
set -u
bin=$1
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
for tool in Xvfb xdotool; do
  command -v $tool > /dev/null || { echo "FAIL: $tool is not installed (deploy/install-deps.sh installs it)"; exit 1; }
done

# Waits up to $2 s for the OCU's stdout to hold a line matching $1.
wait_for() {
  for _ in $(seq $(($2 * 10))); do
    grep -q -- "$1" "$work/ocu.log" && return 0
    kill -0 $ocu 2>/dev/null || break
    sleep 0.1
  done
  fail "the OCU never printed '$1'; it printed: $(cat "$work/ocu.log")"
  return 1
}

# An X server on a free display number (Xvfb picks it and writes it to fd 3).
Xvfb -displayfd 3 -screen 0 1600x1100x24 -nolisten tcp 3> "$work/display" > "$work/xvfb.log" 2>&1 &
for _ in $(seq 50); do [[ -s $work/display ]] && break; sleep 0.1; done
[[ -s $work/display ]] || { echo "FAIL: Xvfb did not start: $(cat "$work/xvfb.log")"; exit 1; }
export DISPLAY=:$(cat "$work/display")

printf 'server: {internal_listen: "127.0.0.1:0"}\nhardware_gateway: {time_scale: 0}\norchestrator: {audit_db: %s/audit.db}\n' "$work" > "$work/all.yaml"
source "$(dirname "$0")/../support/start_server.sh"
start designate-allinone --config "$work/all.yaml" || exit 1
cli=("$bin/designate-cli" --server "$addr" --timeout-s 60)  # sanitizer builds render slowly
gateway=("$bin/designate-cli" --server "$internal" --timeout-s 60)  # the internal port: robot-state

# Bad flags are refused before any window opens.
"$bin/designate-ocu" --server "$addr" --camera nose > /dev/null 2> "$work/err.txt"; rc=$?
[[ $rc -eq 2 ]] && grep -q "no camera 'nose'" "$work/err.txt" || fail "unknown camera: exit $rc, $(cat "$work/err.txt")"

# Under a sanitizer build, the GUI libraries' own allocations kept until exit are not our leaks.
LSAN_OPTIONS="suppressions=$(dirname "$0")/lsan_gui.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}" \
  "$bin/designate-ocu" --server "$addr" --camera mast_camera --client ocu-test --snapshot-dir "$work" --fps 1 \
  > "$work/ocu.log" 2>&1 &
ocu=$!
wait_for "video from mast_camera, 1280x720" 30 || exit 1
window=$(timeout 10 xdotool search --sync --name '^designate-ocu$' | head -1)
[[ -n $window ]] || { echo "FAIL: no designate-ocu window"; exit 1; }
geometry=$(xdotool getwindowgeometry "$window" | grep -o 'Geometry: [0-9x]*')
[[ $geometry == "Geometry: 1280x850" ]] || fail "window is $geometry, not the 1280x720 video plus the 130 px panel"

# The operator clicks the red box: a plan, drawn on the clicked frame.
xdotool mousemove --window "$window" 440 560 click 1
wait_for "ocu: plan pixel (440, 560) of mast_camera" 10
wait_for "ocu: planned " 120 || exit 1
"${cli[@]}" history --limit 1 > "$work/history.txt"
grep -q "ocu-test *plan *OK *pixel (440, 560) on mast_camera" "$work/history.txt" \
  || fail "the audit log does not hold the OCU's plan at the clicked pixel: $(cat "$work/history.txt")"
"${gateway[@]}" robot-state > "$work/before.txt" || fail "robot-state"

xdotool windowfocus --sync "$window"
xdotool key p
wait_for "saved view to $work/ocu-1.png" 10
# PNG width and height are bytes 16..23, big-endian.
size=$(od -An -tu1 -j16 -N8 "$work/ocu-1.png" 2>/dev/null | awk '{print $3*256+$4 "x" $7*256+$8}')
[[ $size == "1280x850" ]] || fail "the saved view is '$size', not 1280x850"

# e executes the plan on screen; the arm moves.
xdotool key e
wait_for "ocu: execute pixel (440, 560) of mast_camera" 10
wait_for "ocu: executed " 120
"${cli[@]}" history --limit 1 > "$work/history.txt"
grep -q "ocu-test *execute *OK *pixel (440, 560) on mast_camera (moved)" "$work/history.txt" \
  || fail "the audit log does not hold the OCU's execution: $(cat "$work/history.txt")"
"${gateway[@]}" robot-state > "$work/after.txt" || fail "robot-state"
cmp -s "$work/before.txt" "$work/after.txt" && fail "the arm's joints did not change after execute"

# Space stops all motion (the gateway then refuses to move); r allows it again.
xdotool key space
wait_for "ocu: STOPPED: all motion halted" 10
"${cli[@]}" designate --camera mast_camera --pixel 700,420 --execute -o "" \
  > /dev/null 2> "$work/err.txt" && fail "an execute went through after the OCU's STOP"
grep -q "FAILED_PRECONDITION.*stopped" "$work/err.txt" || fail "execute after STOP: $(cat "$work/err.txt")"
xdotool key r
wait_for "ocu: motion allowed again" 10

xdotool key q
for _ in $(seq 50); do kill -0 $ocu 2>/dev/null || break; sleep 0.1; done
if kill -0 $ocu 2>/dev/null; then fail "the OCU still runs 5 s after q"; kill -9 $ocu; fi
wait $ocu; rc=$?
[[ $rc -eq 0 ]] || fail "the OCU exited $rc after q"

if ((failures > 0)); then
  echo "--- ocu output"; cat "$work/ocu.log"
  exit 1
fi
echo "ok: designate-ocu planned, executed, stopped, resumed and quit in a real window"
