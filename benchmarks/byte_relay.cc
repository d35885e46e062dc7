#include "benchmarks/byte_relay.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "absl/strings/str_cat.h"

namespace designate::bench {
namespace {

sockaddr_in Loopback(int port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return address;
}

// Copies what `from` has to `to`; false once `from` closed or either failed.
bool Forward(int from, int to, std::atomic<uint64_t>* counted) {
  char buffer[64 * 1024];
  const ssize_t n = read(from, buffer, sizeof(buffer));
  if (n <= 0) return false;
  for (ssize_t sent = 0; sent < n;) {
    const ssize_t k = write(to, buffer + sent, static_cast<size_t>(n - sent));
    if (k <= 0) return false;
    sent += k;
  }
  *counted += static_cast<uint64_t>(n);
  return true;
}

}  // namespace

absl::StatusOr<std::unique_ptr<ByteRelay>> ByteRelay::Start(int target_port) {
  const int listener = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address = Loopback(0);
  socklen_t length = sizeof(address);
  if (listener < 0 || bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof(address)) != 0 ||
      listen(listener, 16) != 0 ||
      getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    if (listener >= 0) close(listener);
    return absl::UnavailableError("the relay cannot listen on 127.0.0.1");
  }
  std::unique_ptr<ByteRelay> relay(new ByteRelay(listener, ntohs(address.sin_port), target_port));
  relay->acceptor_ = std::thread([r = relay.get()] { r->Accept(); });
  return relay;
}

ByteRelay::~ByteRelay() {
  done_ = true;
  shutdown(listener_, SHUT_RDWR);
  close(listener_);
  acceptor_.join();
  std::lock_guard lock(mutex_);
  for (int s : sockets_) shutdown(s, SHUT_RDWR);
  for (std::thread& pump : pumps_) pump.join();
  for (int s : sockets_) close(s);
}

void ByteRelay::Accept() {
  while (!done_) {
    const int client = accept(listener_, nullptr, nullptr);
    if (client < 0) return;
    const int server = socket(AF_INET, SOCK_STREAM, 0);
    const sockaddr_in target = Loopback(target_port_);
    if (server < 0 ||
        connect(server, reinterpret_cast<const sockaddr*>(&target), sizeof(target)) != 0) {
      close(client);
      if (server >= 0) close(server);
      continue;
    }
    std::lock_guard lock(mutex_);
    sockets_.push_back(client);
    sockets_.push_back(server);
    pumps_.emplace_back([this, client, server] { Pump(client, server); });
  }
}

void ByteRelay::Pump(int client, int server) {
  pollfd fds[2] = {{client, POLLIN, 0}, {server, POLLIN, 0}};
  while (!done_) {
    if (poll(fds, 2, 100) < 0) return;
    if ((fds[0].revents & (POLLIN | POLLHUP)) && !Forward(client, server, &to_server_)) break;
    if ((fds[1].revents & (POLLIN | POLLHUP)) && !Forward(server, client, &to_client_)) break;
  }
  shutdown(client, SHUT_RDWR);
  shutdown(server, SHUT_RDWR);
}

}  // namespace designate::bench
