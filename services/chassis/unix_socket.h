#pragma once

// Listening on a Unix domain socket ("unix:/run/designate/gateway.sock"): the internal services'
// plaintext alternative to a TCP port. No network client can reach such a socket, and the file's
// permissions name who may (docs/deploy.md "Roles"): the socket is made 0660 (its owner and group)
// once bound, and the directory it is in is the integrator's to restrict.

#include <string>

#include "absl/status/status.h"

namespace designate::chassis {

/// True for a "unix:" address.
bool IsUnixAddress(const std::string& address);

/// The path of a "unix:" address: INVALID_ARGUMENT naming the address unless it is absolute and
/// fits a socket address (at most 107 bytes).
absl::Status CheckUnixAddress(const std::string& address);

/// Makes the socket path free to bind: nothing there, or a socket no server answers on (left by
/// a killed process), which is removed. UNAVAILABLE when a server is listening there or the path
/// is something other than a socket (neither is ever removed).
absl::Status ClaimUnixSocket(const std::string& address);

/// Restricts the bound socket to its owner and group (0660).
absl::Status RestrictUnixSocket(const std::string& address);

/// Removes the socket file at shutdown (a no-op when it is gone).
void RemoveUnixSocket(const std::string& address);

}  // namespace designate::chassis
