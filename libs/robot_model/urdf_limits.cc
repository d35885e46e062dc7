#include "libs/robot_model/urdf_limits.h"

#include <cctype>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace designate::robot_model {
namespace {

absl::Status OverLimit(absl::string_view what, size_t found, size_t limit) {
  return absl::ResourceExhaustedError(
      absl::StrCat("URDF rejected: ", what, " ", found, " is over the limit of ", limit));
}

/// The end of the markup that opens at `at` and closes with `close`, past it; npos if unclosed.
size_t EndOf(absl::string_view text, size_t at, absl::string_view close) {
  const size_t end = text.find(close, at);
  return end == absl::string_view::npos ? end : end + close.size();
}

/// Past the '>' of the tag opening at `at`, skipping quoted attribute values; npos if unclosed.
size_t EndOfTag(absl::string_view text, size_t at, bool* self_closing) {
  char quote = 0;
  for (size_t i = at; i < text.size(); ++i) {
    const char c = text[i];
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '>') {
      *self_closing = text[i - 1] == '/';
      return i + 1;
    }
  }
  return absl::string_view::npos;
}

absl::string_view TagName(absl::string_view text, size_t at) {
  size_t end = at;
  while (end < text.size() && text[end] != '>' && text[end] != '/' && text[end] != ' ' &&
         text[end] != '\t' && text[end] != '\n' && text[end] != '\r') {
    ++end;
  }
  return text.substr(at, end - at);
}

}  // namespace

absl::Status CheckUrdfLimits(absl::string_view text, const UrdfLimits& limits) {
  if (text.size() > limits.max_bytes)
    return OverLimit("size in bytes", text.size(), limits.max_bytes);
  // The links and joints are counted through the whole file, so that a refusal gives the file's
  // count, not the limit's; the nesting stops the scan at once (it is what would overflow).
  int depth = 0;
  size_t links = 0, joints = 0;
  size_t i = 0;
  while ((i = text.find('<', i)) != absl::string_view::npos) {
    const absl::string_view rest = text.substr(i);
    if (absl::StartsWith(rest, "<!--")) {
      i = EndOf(text, i + 4, "-->");
    } else if (absl::StartsWith(rest, "<![CDATA[")) {
      i = EndOf(text, i + 9, "]]>");
    } else if (absl::StartsWith(rest, "<?")) {
      i = EndOf(text, i + 2, "?>");
    } else if (absl::StartsWith(rest, "<!")) {
      i = EndOf(text, i + 2, ">");
    } else if (absl::StartsWith(rest, "</")) {
      depth = depth > 0 ? depth - 1 : 0;
      i = EndOf(text, i + 2, ">");
    } else {
      const absl::string_view name = TagName(text, i + 1);
      // Not the start of an element (XML names begin with a letter, '_' or ':'): the text is not
      // XML here, and the parser says so, where.
      if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_' ||
                            name[0] == ':')) {
        break;
      }
      if (depth == 1 && name == "link") ++links;
      if (depth == 1 && name == "joint") ++joints;
      bool self_closing = false;
      i = EndOfTag(text, i + 1, &self_closing);
      if (!self_closing && ++depth > limits.max_depth) {
        return OverLimit("element nesting depth", static_cast<size_t>(depth),
                         static_cast<size_t>(limits.max_depth));
      }
    }
    if (i == absl::string_view::npos) break;  // unclosed markup: the parser says where.
  }
  if (links > limits.max_links) return OverLimit("link count", links, limits.max_links);
  if (joints > limits.max_joints) return OverLimit("joint count", joints, limits.max_joints);
  return absl::OkStatus();
}

}  // namespace designate::robot_model
