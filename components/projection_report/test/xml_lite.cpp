// SPDX-License-Identifier: Apache-2.0
#include "xml_lite.hpp"

#include <cctype>
#include <cstdlib>
#include <stdexcept>

namespace mpar::projection_report::testing {

const std::string& XmlElement::at(const std::string& attribute) const {
  const auto it = attributes.find(attribute);
  if (it == attributes.end()) throw std::runtime_error("<" + name + "> has no attribute " + attribute);
  return it->second;
}

double XmlElement::number(const std::string& attribute) const {
  const std::string& s = at(attribute);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) {
    throw std::runtime_error("<" + name + "> " + attribute + "=\"" + s + "\" is not a number");
  }
  return v;
}

std::vector<const XmlElement*> XmlElement::find_all(const std::string& n, const std::string& cls) const {
  std::vector<const XmlElement*> out;
  for (const auto& c : children) {
    if (c.name == n && (cls.empty() || (c.has("class") && c.at("class") == cls))) out.push_back(&c);
    const auto sub = c.find_all(n, cls);
    out.insert(out.end(), sub.begin(), sub.end());
  }
  return out;
}

std::string XmlElement::all_text() const {
  std::string out = text;
  for (const auto& c : children) out += c.all_text();
  return out;
}

namespace {

class Parser {
 public:
  explicit Parser(const std::string& d) : d_(d) {}

  XmlElement document() {
    skip_space();
    if (starts("<?xml")) skip_past("?>");
    while (true) {
      skip_space();
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("<!DOCTYPE")) {
        skip_past(">");
      } else {
        break;
      }
    }
    if (!starts("<")) fail("no document element");
    XmlElement root = element();
    skip_space();
    if (p_ != d_.size()) fail("content after the document element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML offset " + std::to_string(p_) + ": " + what);
  }
  bool starts(const char* s) const { return d_.compare(p_, std::char_traits<char>::length(s), s) == 0; }
  void skip_past(const char* s) {
    const std::size_t e = d_.find(s, p_);
    if (e == std::string::npos) fail(std::string("missing ") + s);
    p_ = e + std::char_traits<char>::length(s);
  }
  void skip_space() {
    while (p_ < d_.size() && std::isspace(static_cast<unsigned char>(d_[p_]))) ++p_;
  }
  std::string name() {
    const std::size_t s = p_;
    while (p_ < d_.size() && (std::isalnum(static_cast<unsigned char>(d_[p_])) || d_[p_] == '-' || d_[p_] == '_' ||
                              d_[p_] == ':' || d_[p_] == '.')) {
      ++p_;
    }
    if (p_ == s) fail("expected a name");
    return d_.substr(s, p_ - s);
  }
  std::string decode(const std::string& raw) const {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] == '<') throw std::runtime_error("XML: '<' in text or attribute: " + raw);
      if (raw[i] != '&') {
        out += raw[i];
        continue;
      }
      const std::size_t e = raw.find(';', i);
      if (e == std::string::npos) throw std::runtime_error("XML: unterminated entity in " + raw);
      const std::string ent = raw.substr(i + 1, e - i - 1);
      if (ent == "amp")
        out += '&';
      else if (ent == "lt")
        out += '<';
      else if (ent == "gt")
        out += '>';
      else if (ent == "quot")
        out += '"';
      else if (ent == "apos")
        out += '\'';
      else if (!ent.empty() && ent[0] == '#')
        out += '?';  // numeric reference: well-formed, value unused
      else
        throw std::runtime_error("XML: unknown entity &" + ent + ";");
      i = e;
    }
    return out;
  }

  XmlElement element() {
    ++p_;  // '<'
    XmlElement el;
    el.name = name();
    while (true) {
      skip_space();
      if (starts("/>")) {
        p_ += 2;
        return el;
      }
      if (starts(">")) {
        ++p_;
        break;
      }
      const std::string key = name();
      skip_space();
      if (!starts("=")) fail("attribute " + key + " without '='");
      ++p_;
      skip_space();
      if (p_ >= d_.size() || (d_[p_] != '"' && d_[p_] != '\'')) fail("attribute " + key + " not quoted");
      const char q = d_[p_++];
      const std::size_t e = d_.find(q, p_);
      if (e == std::string::npos) fail("unterminated attribute " + key);
      if (!el.attributes.emplace(key, decode(d_.substr(p_, e - p_))).second) fail("duplicate attribute " + key);
      p_ = e + 1;
    }
    while (true) {
      const std::size_t lt = d_.find('<', p_);
      if (lt == std::string::npos) fail("<" + el.name + "> is not closed");
      el.text += decode(d_.substr(p_, lt - p_));
      p_ = lt;
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("</")) {
        p_ += 2;
        const std::string n = name();
        if (n != el.name) fail("</" + n + "> closes <" + el.name + ">");
        skip_space();
        if (!starts(">")) fail("bad closing tag");
        ++p_;
        return el;
      } else {
        el.children.push_back(element());
      }
    }
  }

  const std::string& d_;
  std::size_t p_ = 0;
};

}  // namespace

XmlElement parse_xml(const std::string& document) { return Parser(document).document(); }

}  // namespace mpar::projection_report::testing
