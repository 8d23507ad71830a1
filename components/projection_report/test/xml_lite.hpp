// SPDX-License-Identifier: Apache-2.0
#pragma once

// A strict little XML reader for the tests: the report's SVG and HTML must be well-formed
// (balanced tags, quoted attributes, no duplicate attribute, only the five predefined entities
// and numeric references). Throws std::runtime_error naming the offset of the first fault.

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mpar::projection_report::testing {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::vector<XmlElement> children;
  std::string text;  ///< character data directly inside, entities decoded

  bool has(const std::string& attribute) const { return attributes.count(attribute) > 0; }
  const std::string& at(const std::string& attribute) const;
  double number(const std::string& attribute) const;  ///< throws when absent or not a number
  /// Every descendant (not this element) with that name and, if `cls` is given, that class.
  std::vector<const XmlElement*> find_all(const std::string& name, const std::string& cls = "") const;
  /// The text of this element and all descendants, concatenated.
  std::string all_text() const;
};

/// The document element of `document`.
XmlElement parse_xml(const std::string& document);

}  // namespace mpar::projection_report::testing
