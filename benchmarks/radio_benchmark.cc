// What crosses the radio link between an OCU and the robot (#18, docs/deploy.md): every byte of
// the OCU's connection to the orchestrator, counted on the wire by a TCP relay on loopback
// (gRPC over HTTP/2 in plaintext: framing, headers and flow control included; mutual TLS adds
// its record overhead, about 30 bytes a record). The four services run in this process on the
// simulated rig at time_scale 0. Per designation (plan-only and executed, on the red box from
// the mast camera), per second of video at designate-ocu's default 10 frames/s, a reach view, an
// observer's stream, and an idle connection. Prints a markdown table; asserts nothing.
// Usage: radio_benchmark [designations]
#include <grpcpp/create_channel.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "benchmarks/byte_relay.h"
#include "benchmarks/stack.h"
#include "benchmarks/stats.h"

namespace {

using namespace designate;  // NOLINT: a benchmark's main.

struct Row {
  std::string what;
  double to_robot = 0, to_ocu = 0;  // bytes.
  std::string note;
};

v1::DesignateRequest OnTheRedBox(bool execute) {
  v1::DesignateRequest request;
  request.set_camera_id("mast_camera");
  request.mutable_pixel()->set_u(440);
  request.mutable_pixel()->set_v(560);
  request.set_execute(execute);
  request.set_client_id("radio-benchmark");
  return request;
}

int Designate(v1::Orchestrator::Stub& stub, const v1::DesignateRequest& request) {
  grpc::ClientContext context;
  auto reader = stub.Designate(&context, request);
  v1::DesignateEvent event;
  int events = 0;
  while (reader->Read(&event)) ++events;
  const grpc::Status status = reader->Finish();
  if (!status.ok()) std::printf("designation failed: %s\n", status.error_message().c_str());
  return events;
}

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  std::unique_ptr<bench::Stack> stack = bench::MakeStack("lidar_ptu");
  absl::StatusOr<std::unique_ptr<bench::ByteRelay>> relay =
      bench::ByteRelay::Start(stack->server->port());
  if (!relay.ok()) return 1;
  bench::ByteRelay& wire = **relay;
  const std::string through = "127.0.0.1:" + std::to_string(wire.port());
  auto ocu =
      v1::Orchestrator::NewStub(grpc::CreateChannel(through, grpc::InsecureChannelCredentials()));
  std::vector<Row> rows;
  const auto measure = [&](const std::string& what, const std::string& note, auto&& run) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the last call settle.
    wire.Reset();
    run();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    rows.push_back({what, double(wire.to_server()), double(wire.to_client()), note});
  };

  measure("connect and ListCameras", "once per connection (HTTP/2 preface and settings)", [&] {
    grpc::ClientContext context;
    v1::ListCamerasResponse cameras;
    (void)ocu->ListCameras(&context, {}, &cameras);
  });
  std::vector<double> up, down;
  int events = 0;
  for (int k = 0; k < count; ++k) {
    wire.Reset();
    events = Designate(*ocu, OnTheRedBox(false));
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    up.push_back(double(wire.to_server()));
    down.push_back(double(wire.to_client()));
  }
  rows.push_back({"designation, plan-only (median of " + std::to_string(count) + ")",
                  bench::Median(up), bench::Median(down),
                  std::to_string(events) + " events, the result with its path"});
  measure("designation, executed", "MOVE's progress every 10%",
          [&] { events = Designate(*ocu, OnTheRedBox(true)); });
  rows.back().note = std::to_string(events) + " events; MOVE's progress every 10%";
  measure("GetReachView 32x24", "designate-ocu asks every 2 s while the video is live", [&] {
    grpc::ClientContext context;
    v1::GetReachViewRequest request;
    request.set_camera_id("mast_camera");
    v1::ReachView view;
    (void)ocu->GetReachView(&context, request, &view);
  });
  // An observer's stream while another client (in-process, off the wire) designates.
  measure("observer (WatchDesignations), one designation", "activity changes included", [&] {
    grpc::ClientContext context;
    auto watch = ocu->WatchDesignations(&context, {});
    std::thread designating([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      Designate(*stack->stub, OnTheRedBox(false));
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      context.TryCancel();
    });
    v1::WatchEvent event;
    while (watch->Read(&event)) {
    }
    designating.join();
    (void)watch->Finish();
  });
  constexpr double kVideoS = 5.0;
  int frames = 0;
  double jpeg_bytes = 0;
  measure("video, 1 s at designate-ocu's 10 frames/s", "", [&] {
    grpc::ClientContext context;
    v1::StreamFramesRequest request;
    request.set_camera_id("mast_camera");
    request.set_max_rate_hz(10);
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::milliseconds(int(kVideoS * 1000)));
    auto reader = ocu->StreamFrames(&context, request);
    v1::Frame frame;
    while (reader->Read(&frame)) {
      ++frames;
      jpeg_bytes += double(frame.jpeg().size());
    }
    (void)reader->Finish();
  });
  // Per frame on the wire, times 10: the simulated camera renders slower than 10 frames/s on a
  // loaded machine, a real camera does not.
  const double per_frame = rows.back().to_ocu / std::max(frames, 1);
  rows.back().to_robot = rows.back().to_robot / std::max(frames, 1) * 10;
  rows.back().to_ocu = per_frame * 10;
  char note[160];
  std::snprintf(
      note, sizeof(note),
      "%.0f bytes a frame on the wire (JPEG %.0f bytes mean, 1280x720), %d frames in %.0f "
      "s scaled to 10 a second",
      per_frame, jpeg_bytes / std::max(frames, 1), frames, kVideoS);
  rows.back().note = note;
  measure("idle connection, 1 s", "no keepalive configured on this channel",
          [&] { std::this_thread::sleep_for(std::chrono::seconds(2)); });
  rows.back().to_robot /= 2;
  rows.back().to_ocu /= 2;

  std::printf(
      "\nThe OCU's connection to the orchestrator, bytes on the wire (plaintext gRPC).\n\n");
  std::printf(
      "| traffic | OCU to robot, bytes | robot to OCU, bytes | note |\n|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %s | %.0f | %.0f | %s |\n", r.what.c_str(), r.to_robot, r.to_ocu,
                r.note.c_str());
  return 0;
}
