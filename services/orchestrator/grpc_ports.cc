#include "services/orchestrator/grpc_ports.h"

#include <chrono>

namespace designate::orchestrator_service {

void SetDeadline(grpc::ClientContext* context, double seconds) {
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(1000 * seconds)));
}

}  // namespace designate::orchestrator_service
