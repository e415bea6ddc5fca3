#pragma once
// Internal: bounds on a scene's TOML text, checked before toml++ parses it. toml++ recurses once per
// dotted-key part and per nested array or inline table, so 100 KB of "a.a.a…" or "[[[[…" overflows
// the stack and kills the process (and a Python interpreter with it); and a key of megabytes makes
// every message that names it megabytes long. No scene needs more than a handful of either. And
// toml++ is slow on long arrays, so their lengths are bounded too.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace vipro::scene::detail {

constexpr std::size_t max_key_parts = 32;    // parts of one dotted key or table header: a.b.c is 3
constexpr std::size_t max_nesting = 32;      // arrays and inline tables inside one another
constexpr std::size_t max_key_length = 128;  // characters of one key part, bare or quoted
// toml++ takes seconds per 10^6 array elements (about 6 µs each on a loaded 2-core machine, and
// 1 KB of memory): 2·10^6 took minutes and 2 GB. One array holds the largest list a scene needs
// (initial.values of 10^6 agents); the whole text a 2000 x 2000 adjacency and more.
constexpr std::size_t max_array_elements = 1'000'000;  // elements of one array or inline table
constexpr std::size_t max_text_elements = 5'000'000;   // elements of every array of the text together
// the bytes of one scene text or --set: a scene file's bound, for vipro.load's text and overrides too
constexpr std::size_t max_text_bytes = std::size_t{64} << 20;

struct TextProblem {
  std::int64_t line = 1, column = 1;  // 1-based; columns count characters (UTF-8 code points)
  std::string message;
};

// the first place where the text goes beyond a bound above, or nothing; text that is not TOML
// is left for the parser to report
std::optional<TextProblem> check_text_limits(std::string_view text);

// a value or key as an error message shows it: at most `keep` characters, then how long it was
std::string shorten(std::string_view text, std::size_t keep = 80);

}  // namespace vipro::scene::detail
