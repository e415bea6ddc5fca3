// The XML a GraphML file is, tag by tag (xml_scanner.hpp). Every error names the line and column.
#include "xml_scanner.hpp"

#include <algorithm>
#include <charconv>

#include "vipro/scene/error.hpp"

namespace vipro::scene::detail {

namespace {

bool name_char(char c) {
  return c != ' ' && c != '\t' && c != '\n' && c != '\r' && c != '/' && c != '>' && c != '=' && c != '<' &&
         c != '"' && c != '\'';
}

bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// a code point as UTF-8
void append_utf8(std::string& out, std::uint32_t c) {
  if (c < 0x80) {
    out += static_cast<char>(c);
  } else if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (c & 0x3F));
  }
}

}  // namespace

void XmlScanner::fail(std::size_t at, const std::string& message) const {
  at = std::min(at, s_.size());
  const auto line = 1 + std::count(s_.begin(), s_.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  const std::size_t newline = at == 0 ? std::string_view::npos : s_.rfind('\n', at - 1);
  const std::size_t column = newline == std::string_view::npos ? at + 1 : at - newline;
  throw InputError(file_, line, static_cast<std::int64_t>(column), what_ + ": " + message);
}

std::size_t XmlScanner::end_of(std::size_t from, std::string_view terminator, const char* what) const {
  const std::size_t end = s_.find(terminator, from);
  if (end == std::string_view::npos) fail(from, std::string(what) + " that never ends");
  return end;
}

void XmlScanner::decode(std::size_t from, std::size_t to, std::string& out) const {
  for (std::size_t i = from; i < to; ++i) {
    if (s_[i] != '&') {
      out += s_[i];
      continue;
    }
    const std::size_t semi = s_.find(';', i);
    if (semi == std::string_view::npos || semi >= to || semi - i > 12) fail(i, "an '&' that starts no entity");
    const std::string_view e = s_.substr(i + 1, semi - i - 1);
    if (e == "lt") out += '<';
    else if (e == "gt") out += '>';
    else if (e == "amp") out += '&';
    else if (e == "quot") out += '"';
    else if (e == "apos") out += '\'';
    else if (e.size() > 1 && e[0] == '#') {
      const bool hex = e[1] == 'x';
      std::uint32_t c = 0;
      const std::string_view digits = e.substr(hex ? 2 : 1);
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), c, hex ? 16 : 10);
      if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || c == 0 || c > 0x10FFFF)
        fail(i, "the character reference &" + std::string(e) + "; names no character");
      append_utf8(out, c);
    } else {
      fail(i, "unknown entity &" + std::string(e.substr(0, 40)) + ";");
    }
    i = semi;
  }
}

void XmlScanner::read_tag(std::size_t lt, XmlTag& tag) {
  tag = XmlTag{};
  tag.at = lt;
  std::size_t i = lt + 1;
  if (i < s_.size() && s_[i] == '/') {
    tag.closing = true;
    ++i;
  }
  const auto name_at = [&](std::size_t b) {
    std::size_t e = b;
    while (e < s_.size() && name_char(s_[e])) ++e;
    return e;
  };
  std::size_t e = name_at(i);
  if (e == i) fail(lt, "a '<' that starts no tag");
  tag.name = s_.substr(i, e - i);
  if (const std::size_t colon = tag.name.rfind(':'); colon != std::string_view::npos) tag.name.remove_prefix(colon + 1);
  i = e;
  for (;;) {
    while (i < s_.size() && space(s_[i])) ++i;
    if (i >= s_.size()) fail(lt, "a tag that never ends");
    if (s_[i] == '>') break;
    if (s_[i] == '/' && i + 1 < s_.size() && s_[i + 1] == '>' && !tag.closing) {
      tag.empty = true;
      ++i;
      break;
    }
    e = name_at(i);
    if (e == i || tag.closing) fail(i, "unexpected '" + std::string(1, s_[i]) + "' in <" + std::string(tag.name) + ">");
    XmlAttribute a{s_.substr(i, e - i), {}};
    i = e;
    while (i < s_.size() && space(s_[i])) ++i;
    if (i >= s_.size() || s_[i] != '=') fail(i, "the attribute " + std::string(a.name) + " needs =\"value\"");
    ++i;
    while (i < s_.size() && space(s_[i])) ++i;
    if (i >= s_.size() || (s_[i] != '"' && s_[i] != '\''))
      fail(i, "the value of " + std::string(a.name) + " needs quotes");
    const std::size_t close = s_.find(s_[i], i + 1);
    if (close == std::string_view::npos) fail(i, "a quoted value that never ends");
    if (s_.substr(i + 1, close - i - 1).find('<') != std::string_view::npos)
      fail(i, "a '<' inside the value of " + std::string(a.name));
    decode(i + 1, close, a.value);
    for (const XmlAttribute& b : tag.attributes)
      if (b.name == a.name) fail(i, "the attribute " + std::string(a.name) + " is given twice");
    tag.attributes.push_back(std::move(a));
    i = close + 1;
  }
  pos_ = i + 1;
}

bool XmlScanner::next(XmlTag& tag, std::string& text) {
  text.clear();
  while (pos_ < s_.size()) {
    const std::size_t lt = s_.find('<', pos_);
    if (lt == std::string_view::npos) {
      decode(pos_, s_.size(), text);
      pos_ = s_.size();
      return false;
    }
    decode(pos_, lt, text);
    const std::string_view rest = s_.substr(lt);
    if (rest.starts_with("<!--")) {
      pos_ = end_of(lt + 4, "-->", "a comment") + 3;
    } else if (rest.starts_with("<![CDATA[")) {
      const std::size_t end = end_of(lt + 9, "]]>", "a CDATA section");
      text.append(s_.substr(lt + 9, end - lt - 9));
      pos_ = end + 3;
    } else if (rest.starts_with("<?")) {
      pos_ = end_of(lt + 2, "?>", "a processing instruction") + 2;
    } else if (rest.starts_with("<!")) {  // <!DOCTYPE ...>: entities of its own would change the text
      const std::size_t end = end_of(lt + 2, ">", "a declaration");
      if (s_.substr(lt, end - lt).find('[') != std::string_view::npos)
        fail(lt, "a DOCTYPE with an internal subset is not read");
      pos_ = end + 1;
    } else {
      read_tag(lt, tag);
      return true;
    }
  }
  return false;
}

}  // namespace vipro::scene::detail
