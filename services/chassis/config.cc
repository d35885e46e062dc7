#include "services/chassis/config.h"

#include <filesystem>
#include <string>
#include <type_traits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace designate::chassis {
namespace {

const std::vector<std::string> kLogLevels = {"trace", "debug", "info", "warn", "error", "off"};

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

absl::Status CheckKeys(const YAML::Node& section, const std::string& where,
                       const std::vector<std::string>& allowed) {
  if (!section.IsMap()) {
    return absl::InvalidArgumentError(absl::StrCat(where, " must be a mapping"));
  }
  for (const auto& entry : section) {
    const std::string key = entry.first.as<std::string>();
    if (!Contains(allowed, key)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "unknown key '", key, "' in ", where, " (expected: ", absl::StrJoin(allowed, ", "), ")"));
    }
  }
  return absl::OkStatus();
}

template <typename T>
const char* Kind() {
  if constexpr (std::is_same_v<T, std::string>) {
    return "text";
  } else if constexpr (std::is_integral_v<T>) {
    return "an integer";
  } else {
    return "a number";
  }
}

/// `where`.`key` into `value` when present; INVALID_ARGUMENT naming the key and what it holds
/// when it is not a T (never yaml-cpp's bare "bad conversion").
template <typename T>
absl::Status ReadIfPresent(const YAML::Node& section, const std::string& where, const char* key,
                           T* value) {
  const YAML::Node node = section[key];
  if (!node) return absl::OkStatus();
  T read{};
  if (!node.IsScalar() || !YAML::convert<T>::decode(node, read)) {
    return absl::InvalidArgumentError(
        absl::StrCat(where, ".", key, " must be ", Kind<T>(), ", got ",
                     node.IsScalar() ? absl::StrCat("'", node.Scalar(), "'") : "a list or map"));
  }
  *value = std::move(read);
  return absl::OkStatus();
}

// A `tls` mapping: its three paths, loaded (relative ones beside the config file).
absl::StatusOr<wire::TlsPem> ReadTls(const YAML::Node& node, const std::string& where,
                                     const char* ca_key, const std::string& base_dir) {
  const bool server_side = std::string(ca_key) == "client_ca";
  std::vector<std::string> keys = {"cert", "key", ca_key};
  if (server_side) keys.push_back("allowed_clients");
  if (absl::Status s = CheckKeys(node, where, keys); !s.ok()) return s;
  wire::TlsFiles files;
  for (const auto& [key, value] : {std::pair{"cert", &files.cert}, std::pair{"key", &files.key},
                                   std::pair{ca_key, &files.ca}}) {
    if (absl::Status s = ReadIfPresent(node, where, key, value); !s.ok()) return s;
  }
  absl::StatusOr<wire::TlsPem> pem = wire::LoadTls(files, where + ".", base_dir, ca_key);
  if (!pem.ok() || !server_side || !node["allowed_clients"]) return pem;
  const YAML::Node allowed = node["allowed_clients"];
  if (!allowed.IsSequence() || allowed.size() == 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        where,
        ".allowed_clients must be a list of certificate names (leave it out to allow every "
        "certificate client_ca signed)"));
  }
  for (const YAML::Node& name : allowed) {
    const std::string text = name.IsScalar() ? name.as<std::string>() : "";
    if (text.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ".allowed_clients holds an empty or non-text entry"));
    }
    pem->allowed_clients.push_back(text);
  }
  return pem;
}

absl::Status ReadSections(const YAML::Node& doc, const std::vector<std::string>& allowed_sections,
                          const std::string& base_dir, ChassisConfig* config) {
  std::vector<std::string> sections = {"server"};
  sections.insert(sections.end(), allowed_sections.begin(), allowed_sections.end());
  if (absl::Status s = CheckKeys(doc, "the file", sections); !s.ok()) return s;
  if (const YAML::Node server = doc["server"]) {
    if (absl::Status s = CheckKeys(server, "section 'server'",
                                   {"listen", "max_message_mb", "log_level", "tls",
                                    "client_timeout_s", "internal_listen", "internal_tls"});
        !s.ok()) {
      return s;
    }
    for (const auto& [key, value] : {std::pair{"listen", &config->server.listen_address},
                                     std::pair{"log_level", &config->log_level},
                                     std::pair{"internal_listen", &config->internal_listen}}) {
      if (absl::Status s = ReadIfPresent(server, "server", key, value); !s.ok()) return s;
    }
    if (absl::Status s =
            ReadIfPresent(server, "server", "max_message_mb", &config->server.max_message_mb);
        !s.ok()) {
      return s;
    }
    if (absl::Status s =
            ReadIfPresent(server, "server", "client_timeout_s", &config->server.client_timeout_s);
        !s.ok()) {
      return s;
    }
    if (const YAML::Node tls = server["tls"]) {
      absl::StatusOr<wire::TlsPem> pem = ReadTls(tls, "server.tls", "client_ca", base_dir);
      if (!pem.ok()) return pem.status();
      config->server.tls = *std::move(pem);
    }
    if (const YAML::Node tls = server["internal_tls"]) {
      absl::StatusOr<wire::TlsPem> pem = ReadTls(tls, "server.internal_tls", "client_ca", base_dir);
      if (!pem.ok()) return pem.status();
      config->internal_tls = *std::move(pem);
    }
  }
  if (const YAML::Node peers = doc["peers"]; peers && Contains(allowed_sections, "peers")) {
    if (absl::Status s =
            CheckKeys(peers, "section 'peers'", {"gateway", "perception", "kinematics", "tls"});
        !s.ok()) {
      return s;
    }
    for (const auto& [key, value] : {std::pair{"gateway", &config->peers.gateway},
                                     std::pair{"perception", &config->peers.perception},
                                     std::pair{"kinematics", &config->peers.kinematics}}) {
      if (absl::Status s = ReadIfPresent(peers, "peers", key, value); !s.ok()) return s;
    }
    if (const YAML::Node tls = peers["tls"]) {
      absl::StatusOr<wire::TlsPem> pem = ReadTls(tls, "peers.tls", "ca", base_dir);
      if (!pem.ok()) return pem.status();
      config->peers.tls = *std::move(pem);
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ChassisConfig::Validate() const {
  if (absl::Status s = server.Validate(); !s.ok()) return s;
  if (!internal_listen.empty()) {
    // The same checks as server.listen, so that the same mistake on either exits alike (2).
    ServerOptions internal = server;
    internal.listen_address = internal_listen;
    if (absl::Status s = internal.Validate(); !s.ok()) {
      return absl::Status(s.code(), absl::StrCat("server.internal_listen: ", s.message()));
    }
  }
  if (server.listen_address.empty()) {
    return absl::InvalidArgumentError("server.listen is empty: the server needs a HOST:PORT");
  }
  if (!internal_listen.empty() && server.tls && !internal_tls) {
    return absl::InvalidArgumentError(
        "server.internal_listen on a TLS server needs server.internal_tls (the internal "
        "services accept only the internal certificates)");
  }
  if (!Contains(kLogLevels, log_level)) {
    return absl::InvalidArgumentError(absl::StrCat("log level '", log_level, "' is not one of ",
                                                   absl::StrJoin(kLogLevels, ", ")));
  }
  for (const auto& [name, address] :
       {std::pair{"gateway", &peers.gateway}, std::pair{"perception", &peers.perception},
        std::pair{"kinematics", &peers.kinematics}}) {
    if (address->empty()) {
      return absl::InvalidArgumentError(absl::StrCat("peer address '", name, "' is empty"));
    }
  }
  return absl::OkStatus();
}

absl::Status LoadConfigFile(const std::string& path,
                            const std::vector<std::string>& allowed_sections,
                            ChassisConfig* config) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    return absl::NotFoundError(absl::StrCat("config file '", path, "' does not exist"));
  }
  ChassisConfig updated = *config;
  try {
    updated.document = YAML::LoadFile(path);
    if (updated.document.IsNull()) {
      updated.document = YAML::Node(YAML::NodeType::Map);
    }
    const std::string base_dir = std::filesystem::path(path).parent_path().string();
    if (absl::Status s = ReadSections(updated.document, allowed_sections, base_dir, &updated);
        !s.ok()) {
      return absl::Status(s.code(), absl::StrCat(path, ": ", s.message()));
    }
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": ", e.what()));
  }
  updated.source_path = path;
  *config = std::move(updated);
  return absl::OkStatus();
}

}  // namespace designate::chassis
