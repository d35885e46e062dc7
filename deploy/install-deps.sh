#!/usr/bin/env bash
# Installs the Debian bookworm packages this project builds, tests and runs with, and only the ones
# that are missing. Idempotent and quiet when everything is already there, so every entry point
# (./deploy/demo.sh, ./tests/run.sh, .ci/run) can call it first.
#
# Works on a minimal bookworm: it brings the compiler, cmake and pkg-config too. Needs root (or sudo).
set -euo pipefail

packages=(
  # toolchain; clang-14 for the thread-safety check (tests/layout/thread_safety_test.sh), with
  # its runtimes for the fuzzers and ThreadSanitizer (tests/fuzz/run.sh, tests/tsan.sh)
  build-essential cmake pkg-config ccache git ca-certificates openssl clang-format clang-14
  libclang-rt-14-dev
  # RPC
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler libabsl-dev
  # maths, perception, kinematics
  libeigen3-dev libpcl-dev libompl-dev liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev libtinyxml-dev
  libfcl-dev liboctomap-dev libopencv-dev
  # configuration, logging, command lines, storage
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev libsqlite3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev
  # the OCU window test: a virtual X server and a scripted operator
  xvfb xauth xdotool
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

sudo=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
log=$(mktemp)
if ! { "${sudo[@]}" apt-get update -qq && \
       "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  tail -n 30 "$log" >&2
  echo "install-deps: apt-get failed (full log: $log)" >&2
  exit 1
fi
rm -f "$log"
echo "install-deps: done"
