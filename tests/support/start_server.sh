# Sourced by the system-level test scripts. Needs $bin (the executables), $work (a scratch
# directory) and a fail() that records a failure.
#
# start EXE [FLAG...]: starts $bin/EXE on ${LISTEN:-127.0.0.1:0} with the flags, in the
# background; sets pid, and addr from its "serving on HOST:PORT" log line (within 5 s), and
# internal from designate-allinone's "internal services on HOST:PORT" (with server.internal_listen).
# On failure calls fail with the log and returns 1.
start() {
  local exe=$1; shift
  : > "$work/$exe.log"
  "$bin/$exe" --listen "${LISTEN:-127.0.0.1:0}" "$@" > "$work/$exe.log" 2>&1 &
  pid=$!
  addr=""
  for _ in $(seq 100); do
    addr=$(grep -o 'serving on [^ ]*' "$work/$exe.log" | awk '{print $3}')
    internal=$(grep -o 'internal services on [^ ]*' "$work/$exe.log" | awk '{print $4}')
    [[ -n $addr ]] && return 0
    kill -0 $pid 2>/dev/null || break
    sleep 0.05
  done
  fail "$exe did not start: $(cat "$work/$exe.log")"
  return 1
}
