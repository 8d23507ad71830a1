// SPDX-License-Identifier: Apache-2.0
#include "mpar/bag/type_hash.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>

#include "mpar/bag/msg_definitions.hpp"
#include "mpar/bag/sha256.hpp"

namespace mpar::bag {
namespace {

// rosidl_adapter maps .msg `char` to IDL uint8 and `byte` to octet, hence UINT8 / BYTE here.
const std::map<std::string, uint8_t>& primitive_ids() {
  static const std::map<std::string, uint8_t> m = {
      {"bool", field_type::kBoolean},   {"byte", field_type::kByte},     {"char", field_type::kUint8},
      {"int8", field_type::kInt8},      {"uint8", field_type::kUint8},   {"int16", field_type::kInt16},
      {"uint16", field_type::kUint16},  {"int32", field_type::kInt32},   {"uint32", field_type::kUint32},
      {"int64", field_type::kInt64},    {"uint64", field_type::kUint64}, {"float32", field_type::kFloat},
      {"float64", field_type::kDouble}, {"string", field_type::kString}, {"wstring", field_type::kWString}};
  return m;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

bool is_identifier(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Drops a '#' comment that is not inside a quoted default value.
std::string strip_comment(const std::string& line) {
  char quote = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote != 0) {
      if (c == '\\')
        ++i;
      else if (c == quote)
        quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#') {
      return line.substr(0, i);
    }
  }
  return line;
}

bool parse_bound(const std::string& text, uint64_t* out) {
  if (text.empty() || text.size() > 12 ||
      !std::all_of(text.begin(), text.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    return false;
  }
  *out = std::stoull(text);
  return true;
}

// "pkg/Type" or "pkg/msg/Type" -> "pkg/msg/Type"; "" when not of that form.
std::string canonical_type(const std::string& name) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(name);
  while (std::getline(in, part, '/')) parts.push_back(part);
  if (!name.empty() && name.back() == '/') return {};
  if (parts.size() == 2 && is_identifier(parts[0]) && is_identifier(parts[1])) return parts[0] + "/msg/" + parts[1];
  if (parts.size() == 3 && is_identifier(parts[0]) && parts[1] == "msg" && is_identifier(parts[2])) return name;
  return {};
}

// One field type as written in a .msg ("float64[9]", "string<=8[<=3]", "Point[]", "pkg/T").
bool parse_field_type(const std::string& token, const std::string& package, FieldTypeDescription* out) {
  std::string base = token;
  uint8_t offset = 0;
  uint64_t capacity = 0;
  const auto bracket = base.find('[');
  if (bracket != std::string::npos) {
    if (base.back() != ']') return false;
    const std::string inner = base.substr(bracket + 1, base.size() - bracket - 2);
    base = base.substr(0, bracket);
    if (inner.empty()) {
      offset = field_type::kUnboundedSequenceOffset;
    } else if (inner.rfind("<=", 0) == 0) {
      if (!parse_bound(inner.substr(2), &capacity)) return false;
      offset = field_type::kBoundedSequenceOffset;
    } else {
      if (!parse_bound(inner, &capacity)) return false;
      offset = field_type::kArrayOffset;
    }
  }
  FieldTypeDescription t;
  t.capacity = capacity;
  const auto bound = base.find("<=");
  if (bound != std::string::npos) {
    const std::string element = base.substr(0, bound);
    if (element != "string" && element != "wstring") return false;
    if (!parse_bound(base.substr(bound + 2), &t.string_capacity)) return false;
    t.type_id = element == "string" ? field_type::kBoundedString : field_type::kBoundedWString;
  } else if (auto it = primitive_ids().find(base); it != primitive_ids().end()) {
    t.type_id = it->second;
  } else {
    t.nested_type_name = canonical_type(base.find('/') == std::string::npos ? package + "/" + base : base);
    if (t.nested_type_name.empty()) return false;
    t.type_id = field_type::kNestedType;
  }
  t.type_id = static_cast<uint8_t>(t.type_id + offset);
  *out = t;
  return true;
}

void append_json_string(std::string& out, const std::string& s) {
  static const char* kHex = "0123456789abcdef";
  out.push_back('"');
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out.push_back('\\');
      out.push_back(static_cast<char>(c));
    } else if (c < 0x20 || c >= 0x7f) {  // Python's ensure_ascii form; names are ASCII anyway
      out += "\\u00";
      out.push_back(kHex[c >> 4]);
      out.push_back(kHex[c & 15]);
    } else {
      out.push_back(static_cast<char>(c));
    }
  }
  out.push_back('"');
}

void append_individual(std::string& out, const IndividualTypeDescription& d) {
  out += "{\"type_name\": ";
  append_json_string(out, d.type_name);
  out += ", \"fields\": [";
  for (size_t i = 0; i < d.fields.size(); ++i) {
    const FieldDescription& f = d.fields[i];
    if (i > 0) out += ", ";
    out += "{\"name\": ";
    append_json_string(out, f.name);
    out += ", \"type\": {\"type_id\": " + std::to_string(f.type.type_id) +
           ", \"capacity\": " + std::to_string(f.type.capacity) +
           ", \"string_capacity\": " + std::to_string(f.type.string_capacity) + ", \"nested_type_name\": ";
    append_json_string(out, f.type.nested_type_name);
    out += "}}";
  }
  out += "]}";
}

Status invalid(const std::string& message) { return Status::error(ErrorCode::kInvalidArgument, 0, message); }

}  // namespace

Result<IndividualTypeDescription> parse_msg_fields(const std::string& type_name, const std::string& msg_text) {
  Result<IndividualTypeDescription> r;
  r.value.type_name = canonical_type(type_name);
  if (r.value.type_name.empty()) {
    r.status = invalid("type name '" + type_name + "' is not of the form pkg/msg/Type");
    return r;
  }
  const std::string package = r.value.type_name.substr(0, r.value.type_name.find('/'));
  std::istringstream in(msg_text);
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string line = trim(strip_comment(raw));
    if (line.empty()) continue;
    const auto type_end = line.find_first_of(" \t");
    const std::string where = r.value.type_name + " line " + std::to_string(line_no) + " '" + trim(raw) + "'";
    if (type_end == std::string::npos) {
      r.status = invalid(where + ": a field needs a type and a name");
      return r;
    }
    const std::string rest = trim(line.substr(type_end));
    size_t name_end = 0;
    while (name_end < rest.size() &&
           (std::isalnum(static_cast<unsigned char>(rest[name_end])) || rest[name_end] == '_'))
      ++name_end;
    FieldDescription f;
    f.name = rest.substr(0, name_end);
    if (!is_identifier(f.name)) {
      r.status = invalid(where + ": field name must be an identifier");
      return r;
    }
    const std::string after = trim(rest.substr(name_end));
    if (!after.empty() && after[0] == '=') continue;  // a constant: not part of the description
    if (!parse_field_type(line.substr(0, type_end), package, &f.type)) {
      r.status = invalid(where + ": unknown field type '" + line.substr(0, type_end) + "'");
      return r;
    }
    f.default_value = after;
    r.value.fields.push_back(std::move(f));
  }
  if (r.value.fields.empty()) {
    // rosidl_parser gives an empty structure this one member (EMPTY_STRUCTURE_REQUIRED_MEMBER_NAME).
    FieldDescription f;
    f.name = "structure_needs_at_least_one_member";
    f.type.type_id = field_type::kUint8;
    r.value.fields.push_back(std::move(f));
  }
  return r;
}

Result<TypeDescription> type_description_from_ros2msg(const std::string& type_name, const std::string& schema) {
  Result<TypeDescription> r;
  const std::string root = canonical_type(type_name);
  if (root.empty()) {
    r.status = invalid("type name '" + type_name + "' is not of the form pkg/msg/Type");
    return r;
  }
  // Split into sections: the root text, then one per "MSG: pkg/Type" after a line of '='.
  std::map<std::string, std::string> texts;
  std::string current = root;
  std::string text;
  std::istringstream in(schema);
  std::string line;
  bool expect_header = false;
  auto finish = [&] {
    if (!texts.emplace(current, text).second) return false;
    text.clear();
    return true;
  };
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (expect_header) {
      if (t.empty()) continue;
      if (t.rfind("MSG: ", 0) != 0) {
        r.status = invalid("ros2msg schema of " + root + ": a line of '=' must be followed by 'MSG: pkg/Type', got '" +
                           t + "' (IDL sections are not supported)");
        return r;
      }
      current = canonical_type(trim(t.substr(5)));
      if (current.empty()) {
        r.status = invalid("ros2msg schema of " + root + ": bad section name '" + t + "'");
        return r;
      }
      expect_header = false;
      continue;
    }
    if (t.size() >= 3 && t.find_first_not_of('=') == std::string::npos) {
      if (!finish()) {
        r.status = invalid("ros2msg schema of " + root + ": type " + current + " is defined twice");
        return r;
      }
      expect_header = true;
      continue;
    }
    text += line + "\n";
  }
  if (!finish()) {
    r.status = invalid("ros2msg schema of " + root + ": type " + current + " is defined twice");
    return r;
  }
  // Parse the root and every type reachable from it.
  std::map<std::string, IndividualTypeDescription> parsed;
  std::vector<std::string> queue = {root};
  while (!queue.empty()) {
    const std::string name = queue.back();
    queue.pop_back();
    if (parsed.count(name) != 0u) continue;
    auto it = texts.find(name);
    if (it == texts.end()) {
      r.status = invalid("ros2msg schema of " + root + ": referenced type " + name + " has no MSG section");
      return r;
    }
    auto fields = parse_msg_fields(name, it->second);
    if (!fields.ok()) {
      r.status = fields.status;
      return r;
    }
    for (const auto& f : fields.value.fields) {
      if (!f.type.nested_type_name.empty()) queue.push_back(f.type.nested_type_name);
    }
    parsed.emplace(name, std::move(fields.value));
  }
  r.value.type_description = parsed.at(root);
  for (auto& [name, d] : parsed) {  // std::map: sorted by type name, as rosidl sorts them
    if (name != root) r.value.referenced_type_descriptions.push_back(std::move(d));
  }
  return r;
}

std::string type_description_hash_json(const TypeDescription& description) {
  std::string out = "{\"type_description\": ";
  append_individual(out, description.type_description);
  out += ", \"referenced_type_descriptions\": [";
  for (size_t i = 0; i < description.referenced_type_descriptions.size(); ++i) {
    if (i > 0) out += ", ";
    append_individual(out, description.referenced_type_descriptions[i]);
  }
  out += "]}";
  return out;
}

std::string rihs01_hash(const TypeDescription& description) {
  return "RIHS01_" + sha256_hex(type_description_hash_json(description));
}

Result<std::string> type_hash_from_ros2msg(const std::string& type_name, const std::string& schema) {
  auto d = type_description_from_ros2msg(type_name, schema);
  if (!d.ok()) return {d.status, {}};
  return {{}, rihs01_hash(d.value)};
}

std::optional<std::string> type_hash(const std::string& type_name) {
  const auto schema = full_schema_text(type_name);
  if (!schema) return std::nullopt;
  auto h = type_hash_from_ros2msg(type_name, *schema);
  if (!h.ok()) return std::nullopt;
  return h.value;
}

}  // namespace mpar::bag
