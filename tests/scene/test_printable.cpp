// Error messages quote the user's bytes: control bytes must not reach the terminal or cut the
// message short.
#include <catch2/catch.hpp>
#include <string>

#include "vipro/scene/error.hpp"
#include "vipro/scene/printable.hpp"

using vipro::printable;

TEST_CASE("printable shows C0 and C1 controls as \\xNN and keeps text, UTF-8, newlines and tabs") {
  using namespace std::string_literals;
  CHECK(printable("plain 'text' 0..9") == "plain 'text' 0..9");
  CHECK(printable("\x1b[2J") == "\\x1b[2J");
  CHECK(printable("a\0b"s) == "a\\x00b");
  CHECK(printable("del\x7f") == "del\\x7f");
  CHECK(printable("line\nnext\tcol") == "line\nnext\tcol");
  CHECK(printable("\xc2\x9b" "31m") == "\\xc2\\x9b31m");  // U+009B, the one-byte CSI
  CHECK(printable("\xce\xbb\xe2\x82\x82") == "\xce\xbb\xe2\x82\x82");  // λ₂ stays
  CHECK(printable("\xc2\xb0") == "\xc2\xb0");                          // ° stays
  CHECK(printable("end\xc2") == "end\xc2");                            // a cut sequence is not a control
  CHECK(printable(printable("\x1b")) == printable("\x1b"));             // printing twice changes nothing
}

TEST_CASE("an InputError's message and text hold no control byte, whatever the input held") {
  using namespace std::string_literals;
  const vipro::InputError e("ev\x1bil.csv", 2, 3, "found '1\x1b[31mRED\0tail'"s);
  CHECK(std::string(e.what()) == "ev\\x1bil.csv:2:3: found '1\\x1b[31mRED\\x00tail'");
  CHECK(e.message() == "found '1\\x1b[31mRED\\x00tail'");
  CHECK(e.file() == "ev\x1bil.csv");  // the path itself, to open; only its printing is escaped
}
