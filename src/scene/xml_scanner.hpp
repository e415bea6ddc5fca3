#pragma once
// Internal: the tags of an XML document one at a time, for network.edges_file's GraphML
// (graphml_file.cpp). Enough XML for GraphML as networkx, igraph, Gephi and yEd write it: elements,
// attributes in either quote, the five named entities and character references, comments,
// processing instructions, a DOCTYPE without an internal subset, CDATA. Namespace prefixes are
// dropped from element names. Not a validating parser: graphml_file.cpp checks the structure.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vipro::scene::detail {

struct XmlAttribute {
  std::string_view name;
  std::string value;  // entities decoded
};

struct XmlTag {
  std::string_view name;  // without its namespace prefix
  std::vector<XmlAttribute> attributes;
  bool closing = false;   // </name>
  bool empty = false;     // <name ... />
  std::size_t at = 0;     // the offset of its '<', for errors

  const std::string* attribute(std::string_view n) const {
    for (const XmlAttribute& a : attributes)
      if (a.name == n) return &a.value;
    return nullptr;
  }
};

class XmlScanner {
 public:
  // what: the prefix of every message ("network.edges_file")
  XmlScanner(std::string_view text, std::string file, std::string what)
      : s_(text), file_(std::move(file)), what_(std::move(what)) {}

  // the next tag into tag, and the character data since the previous one into text (decoded);
  // false at the end of the document
  bool next(XmlTag& tag, std::string& text);

  // an InputError at the line and column of offset at (both 1-based; the column counts bytes)
  [[noreturn]] void fail(std::size_t at, const std::string& message) const;

 private:
  void decode(std::size_t from, std::size_t to, std::string& out) const;  // character data or a value
  void read_tag(std::size_t lt, XmlTag& tag);
  std::size_t end_of(std::size_t from, std::string_view terminator, const char* what) const;

  std::string_view s_;
  std::size_t pos_ = 0;
  std::string file_;
  std::string what_;
};

}  // namespace vipro::scene::detail
