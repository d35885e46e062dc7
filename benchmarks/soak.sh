#!/usr/bin/env bash
# Soak: N designations (default 1000) through the four services as separate processes on
# loopback, the sim rig instant, with faults injected at random: a peer (gateway, perception or
# kinematics) killed with SIGKILL and restarted, a client dropped mid-designation, a Stop (then
# Resume). Prints each outcome's count and the services' memory at the start and the end.
# Bounded: N designations and MAX_S seconds (default 1800), whichever comes first.
#   benchmarks/soak.sh BIN_DIR [N] [SEED]
set -u
bin=$1; n=${2:-1000}; seed=${3:-1}; max_s=${MAX_S:-1800}
RANDOM=$seed
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; }
source "$(dirname "$0")/../tests/support/start_server.sh"  # start EXE FLAGS...: sets pid, addr

printf 'hardware_gateway: {time_scale: 0}\n' > "$work/gateway.yaml"
printf 'orchestrator: {audit_db: %s/audit.db}\n' "$work" > "$work/orchestrator.yaml"
start designate-hardware-gateway --config "$work/gateway.yaml" || exit 1; gw_pid=$pid gw=$addr
start designate-perception --gateway "$gw" || exit 1; pe_pid=$pid pe=$addr
start designate-kinematics || exit 1; ki_pid=$pid ki=$addr
start designate-orchestrator --config "$work/orchestrator.yaml" --gateway "$gw" --perception "$pe" \
  --kinematics "$ki" || exit 1
or_pid=$pid or=$addr
cli=("$bin/designate-cli" --server "$or" --timeout-s 60)

rss_kb() { awk '/^VmRSS/ {print $2}' "/proc/$1/status" 2>/dev/null || echo 0; }
mib() { awk -v kb="$1" 'BEGIN { printf "%.1f", kb / 1024 }'; }
# Objects of the default scene and pixels between them, as the mast camera sees them.
pixels=(440,560 700,420 900,470 300,500 640,300 1000,600 200,650 640,560 520,480 800,380)
declare -A outcomes faults examples
restart() {  # restart NAME: SIGKILL the peer and start it again on its own port.
  case $1 in
    gateway) kill -9 $gw_pid; wait $gw_pid 2>/dev/null
             LISTEN=$gw start designate-hardware-gateway --config "$work/gateway.yaml" && gw_pid=$pid ;;
    perception) kill -9 $pe_pid; wait $pe_pid 2>/dev/null
                LISTEN=$pe start designate-perception --gateway "$gw" && pe_pid=$pid ;;
    kinematics) kill -9 $ki_pid; wait $ki_pid 2>/dev/null
                LISTEN=$ki start designate-kinematics && ki_pid=$pid ;;
  esac
}
or_rss0=$(rss_kb $or_pid); gw_rss0=$(rss_kb $gw_pid); pe_rss0=$(rss_kb $pe_pid); ki_rss0=$(rss_kb $ki_pid)
start_s=$SECONDS
done_count=0
for ((i = 1; i <= n; i++)); do
  ((SECONDS - start_s < max_s)) || break
  pixel=${pixels[RANDOM % ${#pixels[@]}]}
  ((RANDOM % 2 == 0)) && pixel=440,560  # half on the red box, the object the arm can reach.
  execute=(); ((RANDOM % 3 == 0)) && execute=(--execute)
  roll=$((RANDOM % 100))
  if ((roll < 3)); then
    peer=$(echo gateway perception kinematics | tr ' ' '\n' | sed -n "$((RANDOM % 3 + 1))p")
    restart "$peer"; faults["kill $peer"]=$((${faults["kill $peer"]:-0} + 1))
  fi
  if ((roll >= 3 && roll < 6)); then
    # The client goes away mid-designation: its designation must end and free the arm.
    "${cli[@]}" designate --camera mast_camera --pixel "$pixel" --execute -o "" > /dev/null 2>&1 &
    sleep 0.$((RANDOM % 5 + 1)); kill -9 $! 2>/dev/null; wait $! 2>/dev/null
    faults["dropped client"]=$((${faults["dropped client"]:-0} + 1))
    continue
  fi
  if ((roll >= 6 && roll < 8)); then
    "${cli[@]}" designate --camera mast_camera --pixel "$pixel" --execute -o "" > "$work/out.txt" 2>&1 &
    designation=$!
    sleep 0.$((RANDOM % 3 + 1)); "${cli[@]}" stop > /dev/null 2>&1
    wait $designation
    "${cli[@]}" resume > /dev/null 2>&1
    faults["stop"]=$((${faults["stop"]:-0} + 1))
  else
    "${cli[@]}" designate --camera mast_camera --pixel "$pixel" "${execute[@]}" -o "" > "$work/out.txt" 2>&1
  fi
  if grep -q "^\[DONE" "$work/out.txt"; then
    code=OK
  else
    code=$(grep -oE "(CANCELLED|UNKNOWN|INVALID_ARGUMENT|DEADLINE_EXCEEDED|NOT_FOUND|ALREADY_EXISTS|PERMISSION_DENIED|RESOURCE_EXHAUSTED|FAILED_PRECONDITION|ABORTED|OUT_OF_RANGE|UNIMPLEMENTED|INTERNAL|UNAVAILABLE|DATA_LOSS|UNAUTHENTICATED): [A-Z]*" "$work/out.txt" | head -1)
    [[ -n $code ]] || code="no status: $(tail -1 "$work/out.txt" | cut -c1-60)"
  fi
  outcomes["$code"]=$((${outcomes["$code"]:-0} + 1))
  [[ -n ${examples["$code"]:-} ]] || examples["$code"]=$(grep -m1 -F "${code%%:*}" "$work/out.txt" | cut -c1-400)
  done_count=$((done_count + 1))
done
elapsed=$((SECONDS - start_s))
health=$("$bin/designate-cli" --server "$or" health 2>&1 | tr '\n' ' ')

echo "## Soak: $done_count designations in $elapsed s (seed $seed)"
echo
echo "| outcome (status: stage) | count | first message |"
echo "|---|---|---|"
for k in "${!outcomes[@]}"; do echo "| $k | ${outcomes[$k]} | ${examples[$k]//|/\\|} |"; done | sort -t'|' -k3 -nr
echo
echo "| fault injected | count |"
echo "|---|---|"
for k in "${!faults[@]}"; do echo "| $k | ${faults[$k]} |"; done | sort
echo
echo "| process | RSS at start, MiB | RSS at end, MiB |"
echo "|---|---|---|"
echo "| orchestrator (never killed) | $(mib $or_rss0) | $(mib "$(rss_kb $or_pid)") |"
echo "| gateway | $(mib $gw_rss0) | $(mib "$(rss_kb $gw_pid)") |"
echo "| perception | $(mib $pe_rss0) | $(mib "$(rss_kb $pe_pid)") |"
echo "| kinematics | $(mib $ki_rss0) | $(mib "$(rss_kb $ki_pid)") |"
echo
echo "health at the end: $health"
"${cli[@]}" history --limit 1000 2>/dev/null | grep -c RUNNING | xargs echo "audit rows still RUNNING:"
