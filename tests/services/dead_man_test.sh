#!/usr/bin/env bash
# The dead-man: an operator station that freezes (its process stopped by SIGSTOP, its connection
# still open) stops the arm within server.client_timeout_s (0.5 s by default), because the
# server's HTTP/2 keepalive pings go unanswered and the connection, with the designation on it,
# is dropped. With the dead-man off the arm keeps moving: nothing else notices a frozen client.
# Usage: dead_man_test.sh BIN_DIR
set -u
bin=$1
work=$(mktemp -d)
trap 'kill -CONT $(jobs -p) 2>/dev/null; kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
source "$(dirname "$0")/../support/start_server.sh"  # start EXE FLAGS...: sets pid, addr

now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
arm_moving() { "$bin/designate-cli" --server "$internal" robot-state 2>/dev/null | head -1 | grep -q "arm moving"; }

# Starts an executing designation on the red box, waits for the arm to move, freezes the client
# and prints how many ms the arm kept moving (up to 3000).
frozen_client_run() {
  local timeout_s=$1
  printf 'server: {client_timeout_s: %s, internal_listen: "127.0.0.1:0"}\nhardware_gateway: {time_scale: 1.0}\norchestrator: {audit_db: %s/audit_%s.db}\n' \
    "$timeout_s" "$work" "$timeout_s" > "$work/dm.yaml"
  start designate-allinone --config "$work/dm.yaml" || return 1
  local server_pid=$pid
  "$bin/designate-cli" --server "$addr" --timeout-s 120 designate --camera mast_camera \
    --pixel 440,560 --execute -o "" > "$work/designate_$timeout_s.txt" 2>&1 &
  local cli_pid=$!
  local waited=0
  until arm_moving; do
    sleep 0.1; waited=$((waited + 1))
    if [[ $waited -gt 600 ]]; then
      fail "the arm never moved: $(cat "$work/designate_$timeout_s.txt")"; return 1
    fi
  done
  kill -STOP $cli_pid
  local t0 moving_ms=3000
  t0=$(now_ms)
  while [[ $(( $(now_ms) - t0 )) -lt 3000 ]]; do
    if ! arm_moving; then moving_ms=$(( $(now_ms) - t0 )); break; fi
    sleep 0.02
  done
  kill -CONT $cli_pid; kill $cli_pid 2>/dev/null; wait $cli_pid 2>/dev/null
  kill $server_pid; wait $server_pid 2>/dev/null
  echo $moving_ms
}

with=$(frozen_client_run 0.5) || exit 1
echo "dead-man on (client_timeout_s 0.5): the arm stopped ${with} ms after the client froze"
# 0.5 s to notice, plus the poll and a loaded machine's scheduling.
[[ $with -le 1500 ]] || fail "the arm kept moving ${with} ms after the client froze (client_timeout_s 0.5)"
without=$(frozen_client_run 0) || exit 1
echo "dead-man off: the arm was still moving ${without} ms after the client froze (3000: the whole watch)"
[[ $without -ge 3000 ]] || fail "with the dead-man off the arm stopped after ${without} ms: the test cannot tell"

[[ $failures -eq 0 ]] && echo "ok: a frozen operator station stops the arm" && exit 0
exit 1
