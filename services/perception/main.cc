// designate-perception: where, in 3D, is the thing the operator clicked (designate.v1.Perception).
#include "services/chassis/service_main.h"
#include "services/perception/perception_service.h"

int main(int argc, char** argv) {
  using namespace designate;
  return chassis::RunServiceMain(
      argc, argv,
      {.program = "designate-perception",
       .description = "Perception service: pixel to ray, POI estimate, octree map, ray casting",
       .default_listen = "127.0.0.1:50052",
       .build = [](const chassis::ChassisConfig&) -> absl::StatusOr<chassis::ServiceBundle> {
         chassis::ServiceBundle bundle;
         bundle.services.push_back(perception_service::BuildPerceptionService());
         return bundle;
       }});
}
