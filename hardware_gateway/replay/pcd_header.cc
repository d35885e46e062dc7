#include "hardware_gateway/replay/pcd_header.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace designate::hardware {
namespace {

const char* const kKeys[] = {"FIELDS", "SIZE",   "TYPE",   "COUNT",
                             "WIDTH",  "HEIGHT", "POINTS", "DATA"};

absl::StatusOr<long long> Integer(const std::string& text, const std::string& key) {
  try {
    size_t used = 0;
    const long long value = std::stoll(text, &used);
    if (used != text.size() || value < 0) throw std::invalid_argument(key);
    return value;
  } catch (const std::exception&) {
    return absl::InvalidArgumentError(absl::StrCat(key, " '", text, "' is not a count"));
  }
}

constexpr long long kMaxPointBytes = 1 << 20;  // one point's bytes.
constexpr long long kMaxSide = 1LL << 31;      // WIDTH, HEIGHT.
constexpr long long kMaxPoints = 1LL << 34;    // POINTS.

absl::Status CheckHeader(std::map<std::string, std::vector<std::string>>& header,
                         long long* point_bytes, long long* points, std::string* data) {
  for (const char* key : kKeys) {
    if (!header.contains(key) || header[key].empty())
      return absl::InvalidArgumentError(absl::StrCat("no ", key, " line"));
  }
  const size_t fields = header["FIELDS"].size();
  if (header["SIZE"].size() != fields || header["TYPE"].size() != fields ||
      header["COUNT"].size() != fields) {
    return absl::InvalidArgumentError("FIELDS, SIZE, TYPE and COUNT differ in length");
  }
  *point_bytes = 0;
  for (size_t i = 0; i < fields; ++i) {
    absl::StatusOr<long long> size = Integer(header["SIZE"][i], "SIZE");
    absl::StatusOr<long long> count = Integer(header["COUNT"][i], "COUNT");
    if (!size.ok()) return size.status();
    if (!count.ok()) return count.status();
    if (*size != 1 && *size != 2 && *size != 4 && *size != 8) {
      return absl::InvalidArgumentError(
          absl::StrCat("SIZE ", *size, " of field '", header["FIELDS"][i], "'"));
    }
    const std::string& type = header["TYPE"][i];
    if (type != "F" && type != "I" && type != "U") {
      return absl::InvalidArgumentError(
          absl::StrCat("TYPE '", type, "' of field '", header["FIELDS"][i], "'"));
    }
    if (*count < 1 || *count > kMaxPointBytes) {
      return absl::InvalidArgumentError(absl::StrCat(
          "COUNT ", *count, " of field '", header["FIELDS"][i], "' is not 1..", kMaxPointBytes));
    }
    *point_bytes += *size * *count;
    if (*point_bytes > kMaxPointBytes) {
      return absl::InvalidArgumentError(
          absl::StrCat("a point of ", *point_bytes, " bytes or more is over ", kMaxPointBytes));
    }
  }
  absl::StatusOr<long long> width = Integer(header["WIDTH"][0], "WIDTH");
  absl::StatusOr<long long> height = Integer(header["HEIGHT"][0], "HEIGHT");
  absl::StatusOr<long long> n = Integer(header["POINTS"][0], "POINTS");
  for (const auto* v : {&width, &height, &n}) {
    if (!v->ok()) return v->status();
  }
  // Bounded so that no product below overflows (a fuzzed header held 4306466688538014150).
  if (*width < 0 || *width > kMaxSide || *height < 0 || *height > kMaxSide || *n < 0 ||
      *n > kMaxPoints) {
    return absl::InvalidArgumentError(absl::StrCat("WIDTH ", *width, ", HEIGHT ", *height,
                                                   " or POINTS ", *n, " is out of range"));
  }
  if (*width * *height != *n) {
    return absl::InvalidArgumentError(
        absl::StrCat("WIDTH x HEIGHT = ", *width * *height, " but POINTS = ", *n));
  }
  *points = *n;
  *data = header["DATA"][0];
  if (*data != "ascii" && *data != "binary" && *data != "binary_compressed") {
    return absl::InvalidArgumentError(
        absl::StrCat("DATA '", *data, "' (expected ascii, binary or binary_compressed)"));
  }
  return absl::OkStatus();
}

absl::Status CheckBody(std::ifstream& file, const std::string& data, long long point_bytes,
                       long long points) {
  const std::streampos body = file.tellg();
  file.seekg(0, std::ios::end);
  const long long remaining = static_cast<long long>(file.tellg() - body);
  file.seekg(body);
  if (data == "binary" && remaining < point_bytes * points) {
    return absl::InvalidArgumentError(absl::StrCat("binary data holds ", remaining, " bytes, ",
                                                   points, " points need ", point_bytes * points));
  }
  if (data == "binary_compressed") {
    uint32_t sizes[2] = {0, 0};
    if (remaining < 8 || !file.read(reinterpret_cast<char*>(sizes), 8)) {
      return absl::InvalidArgumentError("binary_compressed data is missing its sizes");
    }
    if (sizes[0] > remaining - 8 || sizes[1] != point_bytes * points) {
      return absl::InvalidArgumentError(
          absl::StrCat("binary_compressed sizes (", sizes[0], " compressed, ", sizes[1],
                       " uncompressed) do not fit the file or its ", points, " points"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

bool PcdShape::Has(const std::string& field) const {
  for (const std::string& f : fields)
    if (f == field) return true;
  return false;
}

absl::Status CheckPcdFile(const std::string& path, PcdShape* shape) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::NotFoundError(absl::StrCat("pcd_file '", path, "' cannot be read"));
  std::map<std::string, std::vector<std::string>> header;
  std::string line;
  for (int lines = 0; lines < 64 && !header.contains("DATA") && std::getline(file, line); ++lines) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> words =
        absl::StrSplit(line, absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
    if (words.empty()) continue;
    const std::string key = words.front();
    words.erase(words.begin());
    header[key] = words;
  }
  long long point_bytes = 0, points = 0;
  std::string data;
  absl::Status status = CheckHeader(header, &point_bytes, &points, &data);
  if (status.ok()) status = CheckBody(file, data, point_bytes, points);
  if (!status.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("pcd_file '", path, "' is not a valid PCD file: ", status.message()));
  }
  if (shape != nullptr) {
    shape->width = std::stoll(header["WIDTH"][0]);
    shape->height = std::stoll(header["HEIGHT"][0]);
    shape->fields = header["FIELDS"];
  }
  return absl::OkStatus();
}

}  // namespace designate::hardware
