// Any request to any of the four services: never a crash, a hang or a sanitizer report. The
// first byte picks the RPC (modulo the table below), the rest is the request in protobuf text
// format (what a client's numbers and strings become is the point, and text lets the fuzzer
// write "nan", "1e308" or a 2^64 - 1 directly), sent through one in-process stack that lives
// for the whole run, so state built by one input (a map, a loaded arm, a stop) meets the next.
// The seeds are the bad-input suite's requests (tests/fuzz/request_seeds.cc writes them).
//
// Left out, for speed alone (each is a render or a sweep of the simulated rig, tens of
// milliseconds to seconds under the sanitizers): GetFrame, StreamFrames, Scan, StreamScan,
// Designate, GetReachView; and WatchDesignations, which waits for events. Their requests'
// fields are checked by the bad-input suite.
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/message.h>
#include <google/protobuf/stubs/logging.h>
#include <google/protobuf/text_format.h>
#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "absl/strings/str_split.h"
#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/kinematics.grpc.pb.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "designate/v1/perception.grpc.pb.h"
#include "tests/fuzz/fuzzed_rpcs.h"
#include "tests/services/in_process_stack.h"

namespace designate {
namespace {

using O = v1::Orchestrator::Stub;
using G = v1::HardwareGateway::Stub;
using P = v1::Perception::Stub;
using K = v1::Kinematics::Stub;

constexpr std::chrono::seconds kDeadline{5};

struct Stack {
  Stack() {
    // The services' logs and protobuf's (a string that is not UTF-8) are silent unless asked
    // for: a line per input costs more than many inputs do.
    if (std::getenv("DESIGNATE_FUZZ_VERBOSE") == nullptr) {
      google::protobuf::SetLogHandler(nullptr);
      spdlog::set_level(spdlog::level::off);
    }
    chassis::ChassisConfig config;
    config.document =
        YAML::Load("{hardware_gateway: {time_scale: 0}, orchestrator: {audit_db: ':memory:'}}");
    server = testing::StartFourServices(config, &peers);
    auto channel = server->InProcessChannel();
    orchestrator = v1::Orchestrator::NewStub(channel);
    gateway = v1::HardwareGateway::NewStub(channel);
    perception = v1::Perception::NewStub(channel);
    kinematics = v1::Kinematics::NewStub(channel);
  }
  chassis::PeerChannels peers;
  std::unique_ptr<chassis::RunningServer> server;
  std::unique_ptr<O> orchestrator;
  std::unique_ptr<G> gateway;
  std::unique_ptr<P> perception;
  std::unique_ptr<K> kinematics;
};

Stack* the_stack = nullptr;

Stack& TheStack() {
  if (the_stack == nullptr) {
    the_stack = new Stack;
    // Shut down at exit, before LeakSanitizer looks: a server left running still holds the
    // worker threads gRPC started under load, which it reports as leaks.
    std::atexit([] {
      delete the_stack;
      the_stack = nullptr;
    });
  }
  return *the_stack;
}

void SetDeadline(grpc::ClientContext* context) {
  context->set_deadline(std::chrono::system_clock::now() + kDeadline);
}

using Call = std::function<void(const uint8_t*, size_t)>;

class SilentErrors : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
};

/// Parse errors are silent (most fuzzed inputs are not requests); with DESIGNATE_FUZZ_VERBOSE
/// set, protobuf logs them and the RPC's type is named (to check the seeds).
bool ParseInto(const uint8_t* data, size_t size, google::protobuf::Message* request) {
  static const bool verbose = std::getenv("DESIGNATE_FUZZ_VERBOSE") != nullptr;
  SilentErrors silent;
  google::protobuf::TextFormat::Parser parser;
  if (!verbose) parser.RecordErrorsTo(&silent);
  const bool parsed =
      parser.ParseFromString(std::string(reinterpret_cast<const char*>(data), size), request);
  if (!parsed && verbose) {
    std::fprintf(stderr, "requests_fuzz: not a %s\n", request->GetTypeName().c_str());
  }
  return parsed;
}

/// `bound` may change the request before it is sent (PlanPath's planning time).
template <typename Stub, typename Request, typename Response>
Call Unary(Stub* stub,
           grpc::Status (Stub::*method)(grpc::ClientContext*, const Request&, Response*),
           std::type_identity_t<std::function<void(Request*)>> bound = nullptr) {
  return [stub, method, bound](const uint8_t* data, size_t size) {
    Request request;
    if (!ParseInto(data, size, &request)) return;
    if (bound) bound(&request);
    grpc::ClientContext context;
    SetDeadline(&context);
    Response response;
    (void)(stub->*method)(&context, request, &response);
  };
}

/// A server stream: a few messages read, then cancelled.
template <typename Stub, typename Request, typename Response>
Call Streamed(Stub* stub,
              std::unique_ptr<grpc::ClientReader<Response>> (Stub::*method)(grpc::ClientContext*,
                                                                            const Request&)) {
  return [stub, method](const uint8_t* data, size_t size) {
    Request request;
    if (!ParseInto(data, size, &request)) return;
    grpc::ClientContext context;
    SetDeadline(&context);
    auto reader = (stub->*method)(&context, request);
    Response response;
    for (int reads = 0; reads < 3 && reader->Read(&response); ++reads) {
    }
    context.TryCancel();
    (void)reader->Finish();
  };
}

std::map<std::string_view, Call> CallsByName(Stack& s) {
  O* o = s.orchestrator.get();
  G* g = s.gateway.get();
  P* p = s.perception.get();
  K* k = s.kinematics.get();
  return {
      {"Orchestrator.ListCameras", Unary(o, &O::ListCameras)},
      {"Orchestrator.Stop", Unary(o, &O::Stop)},
      {"Orchestrator.Resume", Unary(o, &O::Resume)},
      {"Orchestrator.ListDesignations", Unary(o, &O::ListDesignations)},
      {"Orchestrator.GetDiagnostics", Unary(o, &O::GetDiagnostics)},
      {"Orchestrator.GetActivity", Unary(o, &O::GetActivity)},
      {"HardwareGateway.GetRobotDescription", Unary(g, &G::GetRobotDescription)},
      {"HardwareGateway.ListCameras", Unary(g, &G::ListCameras)},
      {"HardwareGateway.GetCameraInfo", Unary(g, &G::GetCameraInfo)},
      {"HardwareGateway.GetRobotState", Unary(g, &G::GetRobotState)},
      {"HardwareGateway.StreamRobotState", Streamed(g, &G::StreamRobotState)},
      {"HardwareGateway.Aim", Unary(g, &G::Aim)},
      {"HardwareGateway.ExecuteTrajectory", Streamed(g, &G::ExecuteTrajectory)},
      {"HardwareGateway.GetBaseState", Unary(g, &G::GetBaseState)},
      {"HardwareGateway.DriveBase", Streamed(g, &G::DriveBase)},
      {"HardwareGateway.DriveBaseVelocity", Unary(g, &G::DriveBaseVelocity)},
      {"HardwareGateway.Stop", Unary(g, &G::Stop)},
      {"HardwareGateway.Resume", Unary(g, &G::Resume)},
      {"HardwareGateway.GetDiagnostics", Unary(g, &G::GetDiagnostics)},
      {"Kinematics.LoadRobot", Unary(k, &K::LoadRobot)},
      {"Kinematics.GetWorkspace", Unary(k, &K::GetWorkspace)},
      {"Kinematics.ComputeGoalPose", Unary(k, &K::ComputeGoalPose)},
      {"Kinematics.SolveIk", Unary(k, &K::SolveIk)},
      // Its planning time bounded, so an input asking for minutes explores instead.
      {"Kinematics.PlanPath", Unary(k, &K::PlanPath,
                                    [](v1::PlanPathRequest* request) {
                                      if (!(request->max_planning_time_s() <= 0.2))
                                        request->set_max_planning_time_s(0.2);
                                    })},
      {"Kinematics.CheckPath", Unary(k, &K::CheckPath)},
      {"Perception.PixelToRay", Unary(p, &P::PixelToRay)},
      {"Perception.EstimatePoi", Unary(p, &P::EstimatePoi)},
      {"Perception.PlanScan", Unary(p, &P::PlanScan)},
      // The chunks of one InsertCloud are separated by "---", as in the bad-input suite.
      {"Perception.InsertCloud",
       [p](const uint8_t* data, size_t size) {
         const std::string text(reinterpret_cast<const char*>(data), size);
         grpc::ClientContext context;
         SetDeadline(&context);
         v1::InsertCloudResponse response;
         auto writer = p->InsertCloud(&context, &response);
         for (absl::string_view part : absl::StrSplit(text, "---")) {
           v1::PointCloudChunk chunk;
           if (!ParseInto(reinterpret_cast<const uint8_t*>(part.data()), part.size(), &chunk) ||
               !writer->Write(chunk)) {
             break;
           }
         }
         writer->WritesDone();
         (void)writer->Finish();
       }},
      {"Perception.CastRay", Unary(p, &P::CastRay)},
      {"Perception.Refine", Unary(p, &P::Refine)},
      {"Perception.ClearMap", Unary(p, &P::ClearMap)},
      {"Perception.GetOccupiedVoxels", Unary(p, &P::GetOccupiedVoxels)},
      {"Perception.GetMapInfo", Unary(p, &P::GetMapInfo)},
  };
}

/// The calls in kFuzzedRpcs's order; a name without a call is a mistake in this file.
std::vector<Call> Calls(Stack& stack) {
  std::map<std::string_view, Call> by_name = CallsByName(stack);
  std::vector<Call> calls;
  for (std::string_view rpc : testing::kFuzzedRpcs) {
    const auto found = by_name.find(rpc);
    if (found == by_name.end()) {
      std::fprintf(stderr, "requests_fuzz: no call for %.*s\n", static_cast<int>(rpc.size()),
                   rpc.data());
      std::abort();
    }
    calls.push_back(found->second);
  }
  return calls;
}

}  // namespace
}  // namespace designate

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const std::vector<designate::Call> calls = designate::Calls(designate::TheStack());
  calls[data[0] % calls.size()](data + 1, size - 1);
  return 0;
}
