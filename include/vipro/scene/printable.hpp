#pragma once
// Input bytes made safe to print. Error messages quote what a user's file holds ("found '...'"),
// and a file can hold anything: a NUL would cut the message short where it is printed as a C
// string, and an ESC or a C1 control (U+0080..U+009F) starts a terminal escape sequence that can
// clear the screen or recolour the rest of the output. Such bytes are shown as \xNN instead; a
// newline and a tab stay, since messages use them. Everything else, UTF-8 included, is kept.

#include <string>
#include <string_view>

namespace vipro {

inline std::string printable(std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  const auto escape = [&out](unsigned char b) {
    out += "\\x";
    out += hex[b >> 4];
    out += hex[b & 0xf];
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto b = static_cast<unsigned char>(text[i]);
    const bool c0 = (b < 0x20 && b != '\n' && b != '\t') || b == 0x7f;
    // C1 controls are the two-byte UTF-8 sequences C2 80 .. C2 9F.
    const bool c1 = b == 0xc2 && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) >= 0x80 &&
                    static_cast<unsigned char>(text[i + 1]) <= 0x9f;
    if (c0) {
      escape(b);
    } else if (c1) {
      escape(b);
      escape(static_cast<unsigned char>(text[++i]));
    } else {
      out += text[i];
    }
  }
  return out;
}

}  // namespace vipro
