#pragma once

// gRPC adapter for perception (designate.v1.Perception): pixel to ray, POI estimate, the octree map
// and ray casting. Until the perception issue lands every RPC answers UNIMPLEMENTED.

#include "designate/v1/perception.grpc.pb.h"
#include "services/chassis/server.h"

namespace designate::perception_service {

class PerceptionService final : public v1::Perception::Service {};

chassis::NamedService BuildPerceptionService();

}  // namespace designate::perception_service
