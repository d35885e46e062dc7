#!/usr/bin/env bash
# Mutual TLS on the OCU-facing port, both ways: certificates from deploy/make-test-certs.sh, the
# all-in-one server with server.tls, designate-cli and designate-ocu as clients. A client without
# a certificate, with one from another CA, or speaking plaintext is refused at the handshake; one
# with a valid certificate works, and the audit log names it by its certificate's subject whatever
# client_id it claims. Then a four-process stack whose internal links use TLS too (peers.tls).
# Usage: tls_test.sh BIN_DIR DEPLOY_DIR
set -u
bin=$1
deploy=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$deploy/make-test-certs.sh" "$work/certs" ocu-alice > /dev/null || { echo "FAIL: make-test-certs.sh"; exit 1; }
c=$work/certs

source "$(dirname "$0")/../support/start_server.sh"  # start EXE FLAGS...: sets pid, addr

# Relative paths resolve beside the config file.
cat > "$work/all.yaml" <<YAML
server: {tls: {cert: certs/server.pem, key: certs/server.key, client_ca: certs/ca.pem}}
hardware_gateway: {time_scale: 0}
orchestrator: {audit_db: $work/audit.db}
YAML
start designate-allinone --config "$work/all.yaml" || exit 1
good=(--ca "$c/ca.pem" --cert "$c/client.pem" --key "$c/client.key")
cli=("$bin/designate-cli" --server "$addr" --timeout-s 5)

"${cli[@]}" "${good[@]}" cameras > "$work/out.txt" 2>&1 || fail "a valid certificate was refused: $(cat "$work/out.txt")"
grep -q mast_camera "$work/out.txt" || fail "cameras over TLS: $(cat "$work/out.txt")"
refused() {  # refused WHAT FLAGS...: the call must fail with UNAVAILABLE (the handshake).
  local what=$1; shift
  if "${cli[@]}" "$@" cameras > "$work/out.txt" 2>&1; then
    fail "$what was let in"
  else
    grep -q "UNAVAILABLE" "$work/out.txt" || fail "$what: not refused at the connection: $(cat "$work/out.txt")"
  fi
}
refused "plaintext"

refused "a certificate from another CA" --ca "$c/ca.pem" --cert "$c/other-client.pem" --key "$c/other-client.key"
refused "a TLS client without a certificate" --ca "$c/ca.pem"
"${cli[@]}" --ca "$c/ca.pem" --cert "$c/client.pem" cameras > "$work/out.txt" 2>&1; rc=$?
[[ $rc -eq 2 ]] && grep -q -- "--key is missing" "$work/out.txt" || fail "--cert without --key: rc $rc, $(cat "$work/out.txt")"
"${cli[@]}" --ca "$c/nowhere.pem" --cert "$c/client.pem" --key "$c/client.key" cameras > "$work/out.txt" 2>&1; rc=$?
[[ $rc -eq 2 ]] && grep -q "nowhere.pem' cannot be read" "$work/out.txt" || fail "unreadable --ca: rc $rc, $(cat "$work/out.txt")"

# The audit log names the certificate's subject, not the client_id the request claims.
"${cli[@]}" "${good[@]}" designate --camera mast_camera --pixel 440,560 --client mallory -o "" > "$work/d.txt" 2>&1 \
  || fail "designation over TLS: $(cat "$work/d.txt")"
"${cli[@]}" "${good[@]}" history --limit 1 > "$work/history.txt" 2>&1 || fail "history: $(cat "$work/history.txt")"
grep -q "CN=ocu-alice" "$work/history.txt" || fail "audit log client is not the certificate subject: $(cat "$work/history.txt")"
grep -q "mallory" "$work/history.txt" && fail "the audit log took the claimed client_id over the certificate"

# designate-ocu connects with the same flags (it lists the cameras before opening a window).
"$bin/designate-ocu" --server "$addr" "${good[@]}" --camera nose > /dev/null 2> "$work/err.txt"; rc=$?
[[ $rc -eq 2 ]] && grep -q "no camera 'nose'" "$work/err.txt" || fail "designate-ocu over TLS: rc $rc, $(cat "$work/err.txt")"
"$bin/designate-ocu" --server "$addr" --camera nose > /dev/null 2> "$work/err.txt"; rc=$?
[[ $rc -eq 1 ]] && grep -q "UNAVAILABLE" "$work/err.txt" || fail "designate-ocu plaintext: rc $rc, $(cat "$work/err.txt")"
kill -TERM $pid; wait $pid 2>/dev/null

# A bad TLS section is a configuration error: exit 2, one line naming the key or file.
printf 'server: {tls: {cert: %s/server.pem, key: %s/server.key}}\n' "$c" "$c" > "$work/half.yaml"
"$bin/designate-perception" --config "$work/half.yaml" > /dev/null 2> "$work/err.txt"; rc=$?
[[ $rc -eq 2 && $(wc -l < "$work/err.txt") -eq 1 ]] && grep -q "server.tls.client_ca is missing" "$work/err.txt" \
  || fail "half a TLS section: rc $rc, $(cat "$work/err.txt")"

# allowed_clients belongs to a server's tls only, and is a list of names.
printf 'server: {tls: {cert: %s/server.pem, key: %s/server.key, client_ca: %s/ca.pem, allowed_clients: []}}\n' \
  "$c" "$c" "$c" > "$work/empty.yaml"
"$bin/designate-kinematics" --config "$work/empty.yaml" > /dev/null 2> "$work/err.txt"; rc=$?
[[ $rc -eq 2 ]] && grep -q "server.tls.allowed_clients must be a list" "$work/err.txt" \
  || fail "an empty allowed_clients: rc $rc, $(cat "$work/err.txt")"
printf 'peers: {tls: {ca: %s/ca.pem, cert: %s/client.pem, key: %s/client.key, allowed_clients: [x]}}\n' \
  "$c" "$c" "$c" > "$work/peers.yaml"
"$bin/designate-orchestrator" --config "$work/peers.yaml" > /dev/null 2> "$work/err.txt"; rc=$?
[[ $rc -eq 2 ]] && grep -q "unknown key 'allowed_clients'" "$work/err.txt" \
  || fail "allowed_clients in peers.tls: rc $rc, $(cat "$work/err.txt")"

# Four processes, every link over mutual TLS: the orchestrator is a client of the other three,
# each with its own certificate. One CA signs the operators' and the services' certificates here,
# so the internal ports name who may call them (allowed_clients): an operator's certificate
# passes the handshake there but no call, except health.
srv="cert: $c/server.pem, key: $c/server.key, client_ca: $c/ca.pem"
printf 'server: {tls: {%s, allowed_clients: [orchestrator, perception]}}\nhardware_gateway: {time_scale: 0}\n' \
  "$srv" > "$work/gw.yaml"
printf 'server: {tls: {%s, allowed_clients: [orchestrator]}}\n' "$srv" > "$work/srv.yaml"
printf 'server: {tls: {%s}}\norchestrator: {audit_db: %s/audit4.db}\n' "$srv" "$work" > "$work/or.yaml"
printf 'peers: {tls: {ca: %s/ca.pem, cert: %s/orchestrator.pem, key: %s/orchestrator.key}}\n' "$c" "$c" "$c" >> "$work/or.yaml"
# Perception takes the robot description from the gateway, over TLS too.
printf 'server: {tls: {%s, allowed_clients: [orchestrator]}}\nperception: {}\n' "$srv" > "$work/pe.yaml"
printf 'peers: {tls: {ca: %s/ca.pem, cert: %s/perception.pem, key: %s/perception.key}}\n' "$c" "$c" "$c" >> "$work/pe.yaml"
if start designate-hardware-gateway --config "$work/gw.yaml" && gw=$addr && gw_pid=$pid &&
   start designate-perception --config "$work/pe.yaml" --gateway "$gw" && pe=$addr && pe_pid=$pid &&
   start designate-kinematics --config "$work/srv.yaml" && ki=$addr && ki_pid=$pid &&
   start designate-orchestrator --config "$work/or.yaml" --gateway "$gw" --perception "$pe" --kinematics "$ki"; then
  "$bin/designate-cli" --server "$addr" "${good[@]}" designate --camera mast_camera --pixel 440,560 -o "" \
    > "$work/d4.txt" 2>&1 || fail "designation over four TLS links: $(cat "$work/d4.txt")"
  "$bin/designate-cli" --server "$gw" cameras > "$work/out.txt" 2>&1 && fail "the gateway took a plaintext client"
  # The operator's certificate on the internal ports: refused per call, naming the client.
  "$bin/designate-cli" --server "$gw" "${good[@]}" robot-state > "$work/out.txt" 2>&1 && fail "the gateway served an operator"
  grep -q "PERMISSION_DENIED: client 'ocu-alice' may not call designate.v1.HardwareGateway/GetRobotState" "$work/out.txt" \
    || fail "the gateway's refusal: $(cat "$work/out.txt")"
  "$bin/designate-cli" --server "$ki" "${good[@]}" workspace > "$work/out.txt" 2>&1 && fail "kinematics served an operator"
  grep -q "PERMISSION_DENIED.*ocu-alice" "$work/out.txt" || fail "kinematics' refusal: $(cat "$work/out.txt")"
  # Perception may read the gateway, not the kinematics service.
  "$bin/designate-cli" --server "$gw" --ca "$c/ca.pem" --cert "$c/perception.pem" --key "$c/perception.key" \
    robot-state > "$work/out.txt" 2>&1 || fail "the gateway refused perception: $(cat "$work/out.txt")"
  "$bin/designate-cli" --server "$ki" --ca "$c/ca.pem" --cert "$c/perception.pem" --key "$c/perception.key" \
    workspace > "$work/out.txt" 2>&1 && fail "kinematics served perception"
  grep -q "PERMISSION_DENIED.*'perception'" "$work/out.txt" || fail "kinematics' refusal of perception: $(cat "$work/out.txt")"
  # Health stays open to any verified client (probes).
  "$bin/designate-health" --server "$gw" "${good[@]}" > "$work/out.txt" 2>&1 \
    || fail "health on the gateway with an operator's certificate: $(cat "$work/out.txt")"
  kill -TERM $pid $gw_pid $pe_pid $ki_pid; wait $pid $gw_pid $pe_pid $ki_pid 2>/dev/null
else
  fail "the four-process stack over TLS did not start"
fi

if ((failures > 0)); then
  echo "$failures check(s) failed"
  exit 1
fi
echo "ok: mutual TLS refuses plaintext, missing and foreign certificates, names clients by subject, carries internal links, and the internal ports serve only the clients they name"
