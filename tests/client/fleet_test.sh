#!/usr/bin/env bash
# A fleet (#18) on loopback: two robots (two all-in-one servers, alpha plaintext, beta with mutual
# TLS) and one that is down, in one fleet file. `designate-cli robots` shows the two up and the
# third down with the reason, and exits 1; --robot designates on each in turn, each designation
# landing in that robot's audit log only; a robot whose certificate does not carry its name is
# refused at the handshake, the others unaffected; a fleet file naming a robot twice, or a robot
# it lacks, is a clear error (exit 2).
# Usage: fleet_test.sh BIN_DIR DEPLOY_DIR
set -u
bin=$1
deploy=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
source "$(dirname "$0")/../support/start_server.sh"  # start EXE FLAGS...: sets pid, addr

"$deploy/make-test-certs.sh" "$work/certs" ocu-fleet > /dev/null || { echo "FAIL: make-test-certs.sh"; exit 1; }
printf 'hardware_gateway: {time_scale: 0}\norchestrator: {audit_db: %s/alpha.db}\n' "$work" > "$work/alpha.yaml"
start designate-allinone --config "$work/alpha.yaml" || exit 1
alpha=$addr
cat > "$work/beta.yaml" <<YAML
server: {tls: {cert: certs/server.pem, key: certs/server.key, client_ca: certs/ca.pem}}
hardware_gateway: {time_scale: 0}
orchestrator: {audit_db: $work/beta.db}
YAML
start designate-allinone --config "$work/beta.yaml" || exit 1
beta=$addr
# The server certificate names localhost and the pod's service names, not "beta": beta's entry
# says which name its certificate carries; "impostor" (the same server under a name its
# certificate lacks) is refused.
cat > "$work/fleet.yaml" <<YAML
robots:
  - {name: alpha, orchestrator: "$alpha"}
  - {name: beta, orchestrator: "$beta", ca: certs/ca.pem, cert: certs/client.pem, key: certs/client.key, tls_name: localhost}
  - {name: impostor, orchestrator: "$beta", ca: certs/ca.pem, cert: certs/client.pem, key: certs/client.key}
  - {name: gone, orchestrator: "127.0.0.1:1"}
YAML
cli=("$bin/designate-cli" --fleet "$work/fleet.yaml" --timeout-s 3)

"${cli[@]}" robots > "$work/robots.txt" 2>&1; rc=$?
[[ $rc -eq 1 ]] || fail "robots with one down: exit $rc, not 1: $(cat "$work/robots.txt")"
grep -Eq "^alpha.*up.*cameras mast_camera" "$work/robots.txt" || fail "alpha not up: $(cat "$work/robots.txt")"
grep -Eq "^beta.*up.*arm free" "$work/robots.txt" || fail "beta not up over TLS: $(cat "$work/robots.txt")"
grep -Eq "^gone.*DOWN \(UNAVAILABLE" "$work/robots.txt" || fail "gone not shown down: $(cat "$work/robots.txt")"
grep -Eq "^impostor.*DOWN" "$work/robots.txt" || fail "a certificate without the robot's name was let in: $(cat "$work/robots.txt")"

# One OCU designates on each robot in turn; each audit log holds its own designation only.
for robot in alpha beta; do
  "${cli[@]}" --robot $robot designate --camera mast_camera --pixel 440,560 --client fleet-ocu -o "" \
    > "$work/d-$robot.txt" 2>&1 || fail "designate on $robot: $(cat "$work/d-$robot.txt")"
done
"${cli[@]}" --robot alpha history > "$work/h-alpha.txt" 2>&1
"${cli[@]}" --robot beta history > "$work/h-beta.txt" 2>&1
[[ $(grep -c fleet-ocu "$work/h-alpha.txt") -eq 1 ]] || fail "alpha's audit log: $(cat "$work/h-alpha.txt")"
[[ $(grep -c "CN=ocu-fleet" "$work/h-beta.txt") -eq 1 ]] || fail "beta's audit log (the certificate's subject): $(cat "$work/h-beta.txt")"
"${cli[@]}" --robot impostor cameras > "$work/i.txt" 2>&1 && fail "impostor answered: $(cat "$work/i.txt")"
grep -q UNAVAILABLE "$work/i.txt" || fail "impostor: not refused at the handshake: $(cat "$work/i.txt")"

# Bad fleet files and names: exit 2 with the reason; nothing else is touched.
"${cli[@]}" --robot nobody cameras > "$work/n.txt" 2>&1; rc=$?
[[ $rc -eq 2 ]] && grep -q "no robot 'nobody' (it has: alpha, beta, impostor, gone)" "$work/n.txt" \
  || fail "unknown robot: rc $rc, $(cat "$work/n.txt")"
printf 'robots:\n  - {name: alpha, orchestrator: "%s"}\n  - {name: alpha, orchestrator: "%s"}\n' "$alpha" "$beta" > "$work/twice.yaml"
"$bin/designate-cli" --fleet "$work/twice.yaml" --robot alpha cameras > "$work/t.txt" 2>&1; rc=$?
[[ $rc -eq 2 ]] && grep -q "names robot 'alpha' twice (entries 1 and 2)" "$work/t.txt" || fail "a robot named twice: rc $rc, $(cat "$work/t.txt")"
printf 'robots:\n  - {name: half, orchestrator: "%s", ca: certs/ca.pem}\n' "$beta" > "$work/half.yaml"
"$bin/designate-cli" --fleet "$work/half.yaml" robots > "$work/h.txt" 2>&1; rc=$?
[[ $rc -eq 2 ]] && grep -q "TLS needs all of ca, cert and key (or none), got 1" "$work/h.txt" || fail "TLS given in part: rc $rc, $(cat "$work/h.txt")"
printf 'robots:\n  - {name: typo, orchestrator: "%s", cer: certs/ocu.pem}\n' "$beta" > "$work/typo.yaml"
"$bin/designate-cli" --fleet "$work/typo.yaml" robots > "$work/ty.txt" 2>&1; rc=$?
[[ $rc -eq 2 ]] && grep -q "unknown key 'cer'" "$work/ty.txt" || fail "a misspelt key: rc $rc, $(cat "$work/ty.txt")"
"$bin/designate-cli" --robot alpha cameras > "$work/nf.txt" 2>&1; rc=$?
[[ $rc -eq 2 ]] && grep -q -- "--robot needs --fleet" "$work/nf.txt" || fail "--robot without --fleet: rc $rc, $(cat "$work/nf.txt")"

if ((failures > 0)); then echo "$failures check(s) failed"; exit 1; fi
echo "ok: a fleet of two robots and one down; designations on each; wrong certificate names and bad fleet files refused"
