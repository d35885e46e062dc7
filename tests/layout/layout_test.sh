#!/usr/bin/env bash
# The dependency rule of docs/architecture.md, checked on what each file includes:
#   - libs/ and hardware_gateway/ (the pure libraries and the device layer) include no gRPC, no
#     generated protobuf header (.pb.h), nothing under proto/, services/ or client/;
#   - libs/ includes nothing from hardware_gateway/ (the device layer sits above the libraries);
#   - client/ includes nothing under services/ (clients use the API and the client library);
#   - services/ includes nothing under client/; proto/wire/ nothing under services/ or client/;
#   - among libs/, a library includes only libraries of a lower level (below), never a sibling
#     or one above: common 0; geometry, config 1; camera, robot_model 2; kinematics,
#     perception 3; orchestration 4.
# Usage: layout_test.sh SOURCE_ROOT        checks the tree; exit 1 listing every violation
#        layout_test.sh --self-test        shows the check fails on a planted violation
set -u

# The level of each library under libs/ (docs/architecture.md): includes go down only.
declare -A level=([common]=0 [geometry]=1 [config]=1 [camera]=2 [robot_model]=2 [kinematics]=3
                  [perception]=3 [orchestration]=4)

library_order() {  # root: prints every include of a library at the same level or above
  local root=$1 lib dir
  for dir in "$root"/libs/*/; do
    lib=$(basename "$dir")
    if [[ -z ${level[$lib]+x} ]]; then
      echo "libs/$lib   <- a library with no level: add it to layout_test.sh and docs/architecture.md"
      continue
    fi
    grep -rnoE --include='*.h' --include='*.cc' '^[[:space:]]*#[[:space:]]*include[[:space:]]*"libs/[a-z_]+/' "$dir" |
      while IFS= read -r hit; do
        local used=${hit##*libs/}; used=${used%/}
        [[ $used == "$lib" ]] && continue
        if [[ -z ${level[$used]+x} || ${level[$used]} -ge ${level[$lib]} ]]; then
          echo "${hit%%:*}: libs/$lib (level ${level[$lib]}) includes libs/$used (level ${level[$used]:-none})   <- libraries include only lower levels"
        fi
      done
  done
}

check() {  # root: prints violations, returns 1 when there is any
  local root=$1 found=0
  violations() {  # dir, regex, rule
    local dir=$1 regex=$2 rule=$3
    [[ -d $root/$dir ]] || return 0
    grep -rnE --include='*.h' --include='*.cc' --include='*.hpp' --include='*.cpp' \
      "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($regex)" "$root/$dir" |
      sed "s|^$root/||; s|\$|   <- $rule|"
  }
  local out
  out=$(
    violations libs 'grpc|grpcpp/|[^">]*\.pb\.h|proto/|services/|client/' "libs/ must not see gRPC, protobuf, services or clients"
    violations hardware_gateway 'grpc|grpcpp/|[^">]*\.pb\.h|proto/|services/|client/' "hardware_gateway/ must not see gRPC, protobuf, services or clients"
    violations libs 'hardware_gateway/' "libs/ must not include the device layer"
    violations client 'services/' "client/ must not include services/"
    violations services 'client/' "services/ must not include client/"
    violations proto/wire 'services/|client/' "proto/wire/ must not include services/ or client/"
    library_order "$root"
  )
  if [[ -n $out ]]; then
    echo "$out"
    return 1
  fi
  return 0
}

if [[ ${1:-} == --self-test ]]; then
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  mkdir -p "$work/libs/camera" "$work/libs/kinematics" "$work/hardware_gateway" "$work/client" \
    "$work/services" "$work/proto/wire"
  echo '#include "libs/geometry/angles.h"' > "$work/libs/camera/ok.cc"
  check "$work" > /dev/null || { echo "FAIL: a clean tree was flagged"; exit 1; }
  for bad in 'libs/camera/a.h:#include <grpcpp/grpcpp.h>' 'libs/camera/b.cc:#include "designate/v1/common.pb.h"' \
             'hardware_gateway/c.cc:  #  include "services/chassis/server.h"' 'client/d.cc:#include "services/x.h"' \
             'libs/camera/e.cc:#include "hardware_gateway/rig.h"' 'services/f.cc:#include "client/fleet.h"' \
             'proto/wire/g.cc:#include "services/chassis/server.h"' \
             'libs/camera/h.cc:#include "libs/orchestration/designation.h"' \
             'libs/kinematics/i.cc:#include "libs/perception/voxel_map.h"'; do
    file=${bad%%:*} line=${bad#*:}
    echo "$line" > "$work/$file"
    if check "$work" > /dev/null; then echo "FAIL: '$line' in $file was not flagged"; exit 1; fi
    rm "$work/$file"
  done
  echo "layout self-test: every planted violation was flagged"
  exit 0
fi

root=${1:?usage: layout_test.sh SOURCE_ROOT | --self-test}
if ! check "$root"; then
  echo "FAIL: the files above break the dependency rule (docs/architecture.md)"
  exit 1
fi
echo "layout: libs/, hardware_gateway/ and client/ keep the dependency rule"
