#include "services/chassis/unix_socket.h"

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace designate::chassis {
namespace {

constexpr char kPrefix[] = "unix:";

std::string PathOf(const std::string& address) { return address.substr(sizeof(kPrefix) - 1); }

/// True when a server accepts connections on the socket at `path`.
bool Answers(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path.data(), path.size());
  const bool connected =
      ::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0;
  ::close(fd);
  return connected;
}

}  // namespace

bool IsUnixAddress(const std::string& address) { return absl::StartsWith(address, kPrefix); }

absl::Status CheckUnixAddress(const std::string& address) {
  const std::string path = PathOf(address);
  if (path.empty() || path.front() != '/') {
    return absl::InvalidArgumentError(absl::StrCat(
        "listen address '", address, "' needs an absolute path (unix:/run/designate/x.sock)"));
  }
  if (path.size() >= sizeof(sockaddr_un{}.sun_path)) {
    return absl::InvalidArgumentError(absl::StrCat("listen address '", address, "': the path is ",
                                                   path.size(), " bytes, a socket's limit is ",
                                                   sizeof(sockaddr_un{}.sun_path) - 1));
  }
  return absl::OkStatus();
}

absl::Status ClaimUnixSocket(const std::string& address) {
  const std::string path = PathOf(address);
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) return absl::OkStatus();  // nothing there.
  if (!S_ISSOCK(info.st_mode)) {
    return absl::UnavailableError(
        absl::StrCat("cannot listen on ", address, ": the path exists and is not a socket"));
  }
  if (Answers(path)) {
    return absl::UnavailableError(
        absl::StrCat("cannot listen on ", address, ": a server is listening there"));
  }
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
    return absl::UnavailableError(absl::StrCat(
        "cannot listen on ", address, ": cannot remove its stale socket: ", std::strerror(errno)));
  }
  return absl::OkStatus();
}

absl::Status RestrictUnixSocket(const std::string& address) {
  if (::chmod(PathOf(address).c_str(), 0660) != 0) {
    return absl::UnavailableError(absl::StrCat("cannot restrict ", address,
                                               " to its owner and group: ", std::strerror(errno)));
  }
  return absl::OkStatus();
}

void RemoveUnixSocket(const std::string& address) { (void)::unlink(PathOf(address).c_str()); }

}  // namespace designate::chassis
