#pragma once

// gRPC adapter for perception (designate.v1.Perception). Implemented so far: EstimatePoi (SPEC
// step 4, over libs/perception). PixelToRay, PlanScan, the octree map and ray casting answer
// UNIMPLEMENTED until the rest of the perception issue lands.

#include "designate/v1/perception.grpc.pb.h"
#include "services/chassis/server.h"

namespace designate::perception_service {

class PerceptionService final : public v1::Perception::Service {
 public:
  grpc::Status EstimatePoi(grpc::ServerContext* context, const v1::EstimatePoiRequest* request,
                           v1::EstimatePoiResponse* response) override;
};

chassis::NamedService BuildPerceptionService();

}  // namespace designate::perception_service
