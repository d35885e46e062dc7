#pragma once

// A TCP relay on 127.0.0.1 that counts the bytes each way: what a client's connection puts on
// the wire (HTTP/2 framing, headers, pings and all), for the radio-link benchmark. Loopback only.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/status/statusor.h"

namespace designate::bench {

class ByteRelay {
 public:
  /// Listens on 127.0.0.1 at a free port and forwards each connection to 127.0.0.1:target_port.
  static absl::StatusOr<std::unique_ptr<ByteRelay>> Start(int target_port);
  ~ByteRelay();
  ByteRelay(const ByteRelay&) = delete;
  ByteRelay& operator=(const ByteRelay&) = delete;

  int port() const { return port_; }
  uint64_t to_server() const { return to_server_; }  // client to server, bytes.
  uint64_t to_client() const { return to_client_; }
  void Reset() { to_server_ = to_client_ = 0; }

 private:
  ByteRelay(int listener, int port, int target_port)
      : listener_(listener), port_(port), target_port_(target_port) {}
  void Accept();
  void Pump(int client, int server);

  const int listener_, port_, target_port_;
  std::atomic<bool> done_{false};
  std::atomic<uint64_t> to_server_{0}, to_client_{0};
  std::thread acceptor_;
  std::mutex mutex_;
  std::vector<std::thread> pumps_;
  std::vector<int> sockets_;  // to close at the end.
};

}  // namespace designate::bench
