// SPDX-License-Identifier: Apache-2.0
#pragma once
// RIHS01 type hashes (REP 2011) as rosidl computes them, from ros2msg texts: the value rosbag2
// (Iron and later) stores as `topic_type_hash` channel metadata and `type_description_hash`.
//
// Hash = "RIHS01_" + hex(SHA-256(JSON)), the JSON being the type description with field order,
// key order and separators of rosidl_generator_type_description: {"type_description": {...},
// "referenced_type_descriptions": [...sorted by type name...]}, each individual description
// {"type_name": "pkg/msg/T", "fields": [{"name": ..., "type": {"type_id": N, "capacity": N,
// "string_capacity": N, "nested_type_name": "pkg/msg/U"}}, ...]}, separators ", " and ": ".
// Constants, comments and default values do not enter the hash.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mpar/bag/status.hpp"

namespace mpar::bag {

/// type_description_interfaces/msg/FieldType ids. Arrays add 48, bounded sequences 96,
/// unbounded sequences 144 to the element's id.
namespace field_type {
inline constexpr uint8_t kNestedType = 1, kInt8 = 2, kUint8 = 3, kInt16 = 4, kUint16 = 5, kInt32 = 6, kUint32 = 7,
                         kInt64 = 8, kUint64 = 9, kFloat = 10, kDouble = 11, kChar = 13, kBoolean = 15, kByte = 16,
                         kString = 17, kWString = 18, kBoundedString = 21, kBoundedWString = 22;
inline constexpr uint8_t kArrayOffset = 48, kBoundedSequenceOffset = 96, kUnboundedSequenceOffset = 144;
}  // namespace field_type

struct FieldTypeDescription {
  uint8_t type_id = 0;
  uint64_t capacity = 0;         ///< array size or sequence bound; 0 otherwise
  uint64_t string_capacity = 0;  ///< bound of a bounded (w)string element; 0 otherwise
  std::string nested_type_name;  ///< "pkg/msg/Type" for nested types; "" otherwise
};

struct FieldDescription {
  std::string name;
  FieldTypeDescription type;
  std::string default_value;  ///< as written in the .msg; not hashed
};

struct IndividualTypeDescription {
  std::string type_name;  ///< "pkg/msg/Type"
  std::vector<FieldDescription> fields;
};

struct TypeDescription {
  IndividualTypeDescription type_description;
  /// Every type reachable from the fields, each once, sorted by type name.
  std::vector<IndividualTypeDescription> referenced_type_descriptions;
};

/// Fields of one .msg text of `type_name` ("pkg/msg/Type"; relative nested names resolve to the
/// same package). Comments, blank lines and constants are skipped; a struct without fields gets
/// rosidl's `uint8 structure_needs_at_least_one_member`. kInvalidArgument names the bad line.
Result<IndividualTypeDescription> parse_msg_fields(const std::string& type_name, const std::string& msg_text);

/// Type description of `type_name` from a schema in rosbag2's ros2msg layout (the root text, then
/// per dependency "====...\nMSG: pkg/Type\n" + text). kInvalidArgument when a referenced type has
/// no section or a line does not parse.
Result<TypeDescription> type_description_from_ros2msg(const std::string& type_name, const std::string& schema);

/// The exact JSON text rosidl hashes (no default values).
std::string type_description_hash_json(const TypeDescription& description);

/// "RIHS01_" + 64 lower-case hex digits.
std::string rihs01_hash(const TypeDescription& description);

/// rihs01_hash(type_description_from_ros2msg(type_name, schema)).
Result<std::string> type_hash_from_ros2msg(const std::string& type_name, const std::string& schema);

/// RIHS01 hash of a type of MPAR's message table (msg_definitions.hpp); nullopt if the type or a
/// dependency is not in the table.
std::optional<std::string> type_hash(const std::string& type_name);

}  // namespace mpar::bag
