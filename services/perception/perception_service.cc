#include "services/perception/perception_service.h"

namespace designate::perception_service {

chassis::NamedService BuildPerceptionService() {
  return {v1::Perception::service_full_name(), std::make_unique<PerceptionService>()};
}

}  // namespace designate::perception_service
