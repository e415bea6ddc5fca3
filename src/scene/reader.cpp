#include "reader.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "text_limits.hpp"
#include "vipro/scene/error.hpp"

namespace vipro::scene::detail {

namespace {

std::string fmt_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1] ? 1u : 0u)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

bool bare_word(std::string_view v) {
  if (v.empty() || !(std::isalpha(static_cast<unsigned char>(v[0])) || v[0] == '_')) return false;
  return std::all_of(v.begin(), v.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// a number TOML cannot hold: an integer beyond 64 bits, or a float beyond a double's range, said as
// such (toml++ refuses both as it refuses any text that is no value)
std::optional<std::string> out_of_range_number(const std::string& value) {
  std::string digits;  // the value without its sign and TOML's digit separators
  for (std::size_t i = (value.starts_with('+') || value.starts_with('-')) ? 1 : 0; i < value.size(); ++i)
    if (value[i] != '_') digits += value[i];
  if (digits.empty() || !std::isdigit(static_cast<unsigned char>(digits[0]))) return std::nullopt;
  const bool integer = std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
  if (integer) {
    const std::string_view largest = "9223372036854775807";
    const bool beyond = digits[0] != '0' && (digits.size() > largest.size() || (digits.size() == largest.size() && digits > largest));
    if (beyond) return "'" + shorten(value) + "' is an integer beyond 64 bits (±9223372036854775807); write it as a float (1e20)";
    return std::nullopt;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(digits.c_str(), &end);
  if (end == digits.c_str() + digits.size() && errno == ERANGE && std::isinf(v))
    return "'" + shorten(value) + "' is beyond a double's range (magnitudes up to 1.8e308)";
  return std::nullopt;
}

// a --set that toml++ cannot read, said in the scene's words (toml++'s own, "Error while parsing
// floating-point", name neither the key nor what to write instead)
InputError not_key_value(const std::string& source, const std::string& key, const std::string& value,
                         const toml::parse_error& e) {
  const auto value_column = static_cast<std::int64_t>(key.size()) + 2;
  const auto column = static_cast<std::int64_t>(e.source().begin.column);
  if (column < value_column)
    return InputError(source, 1, std::max<std::int64_t>(column, 1),
                      "not a valid KEY=VALUE: '" + shorten(key) + "' is no key (dotted words of letters, digits, "
                      "'-' and '_', or quoted parts)");
  if (const auto range = out_of_range_number(value))
    return InputError(source, 1, value_column, "not a valid KEY=VALUE: " + shorten(key) + ": " + *range);
  return InputError(source, 1, value_column,
                    "not a valid KEY=VALUE: " + shorten(key) + ": '" + shorten(value) + "' is no TOML value; write a "
                    "string in quotes (" + shorten(key, 40) + "=\"...\"), a number, true or false, an array [...] "
                    "or a table {...}");
}

}  // namespace

void fail_at(const toml::source_region& where, const Origin& origin, const std::string& message) {
  const std::string file = where.path ? *where.path : origin.file;
  throw InputError(file, static_cast<std::int64_t>(where.begin.line),
                   static_cast<std::int64_t>(where.begin.column), message);
}

void fail_at(const toml::node& node, const Origin& origin, const std::string& message) {
  fail_at(node.source(), origin, message);
}

std::string describe(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string ('" + shorten(*n.value<std::string_view>()) + "')";
    case toml::node_type::integer: return "an integer (" + std::to_string(*n.value<std::int64_t>()) + ")";
    case toml::node_type::floating_point: return "a float (" + fmt_number(*n.value<double>()) + ")";
    case toml::node_type::boolean: return *n.value<bool>() ? "a boolean (true)" : "a boolean (false)";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

std::string did_you_mean(std::string_view word, const std::set<std::string>& candidates) {
  std::string best;
  std::size_t best_d = 3;  // suggest only near misses: at most 2 edits
  for (const std::string& c : candidates) {
    std::string_view tail = c;
    // compare against the last component too ("dealy" ~ "network.delay")
    if (word.find('.') == std::string_view::npos)
      if (auto dot = tail.rfind('.'); dot != std::string_view::npos) tail = tail.substr(dot + 1);
    // the edit distance is at least the difference in length: a long word is no near miss, and
    // is not compared character by character with every key
    if ((word.size() > tail.size() ? word.size() - tail.size() : tail.size() - word.size()) >= best_d) continue;
    const std::size_t d = edit_distance(word, tail);
    if (d < best_d) best_d = d, best = c;
  }
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

Overrides::Overrides(std::span<const std::string> args) {
  int index = 0;
  for (const std::string& arg : args) {
    ++index;
    std::string shown;  // the argument as the message shows it: a line break as \n
    for (char c : arg) shown += c == '\n' ? std::string("\\n") : c == '\r' ? std::string("\\r") : std::string(1, c);
    const std::string source = "--set[" + std::to_string(index) + "] '" + shorten(shown) + "'";
    const auto eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(source, 1, 1, "expected KEY=VALUE, for example network.delay=70");
    if (const auto problem = check_text_limits(arg))
      throw InputError(source, problem->line, problem->column, problem->message);
    const std::string key = arg.substr(0, eq);
    const std::string value = arg.substr(eq + 1);
    // one --set is one key: a line break would let it set several keys and whole tables
    if (const auto at = arg.find_first_of("\n\r"); at != std::string::npos)
      throw InputError(source, 1, static_cast<std::int64_t>(at) + 1, "a --set holds one KEY=VALUE on one line");
    if (value.empty())
      throw InputError(source, 1, static_cast<std::int64_t>(eq) + 2, "missing value after '='");
    toml::table parsed;
    try {
      parsed = toml::parse(arg, source);
    } catch (const toml::parse_error& e) {
      if (!bare_word(value)) throw not_key_value(source, key, value, e);
      try {  // a bare word is a string: --set gain.mode=constant
        parsed = toml::parse(key + "=\"" + value + "\"", source);
      } catch (const toml::parse_error& e2) {
        throw InputError(source, 1, static_cast<std::int64_t>(e2.source().begin.column),
                         "not a valid KEY=VALUE: " + std::string(e2.description()));
      }
    }
    auto owned = std::make_unique<toml::table>(std::move(parsed));
    std::function<void(const toml::table&, const std::string&)> flatten =
        [&](const toml::table& t, const std::string& prefix) {
          for (const auto& [k, v] : t) {
            const std::string path = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
            if (const toml::table* sub = v.as_table())
              flatten(*sub, path);
            else
              leaves_[path] = &v;  // a later --set of the same key wins
          }
        };
    flatten(*owned, "");
    storage_.push_back(std::move(owned));
  }
}

const toml::node* Overrides::take(const std::string& dotted) {
  auto it = leaves_.find(dotted);
  if (it == leaves_.end()) return nullptr;
  used_.insert(dotted);
  return it->second;
}

void Overrides::check_all_used(const std::set<std::string>& known) const {
  for (const auto& [key, node] : leaves_)
    if (!used_.contains(key))
      fail_at(*node, Origin{"--set"}, "unknown key '" + key + "'" + did_you_mean(key, known));
}

namespace {

// FNV-1a over bytes, with a tag before each value so that types and nesting cannot alias
struct NodeHash {
  std::uint64_t h = 0xcbf29ce484222325ull;
  void byte(unsigned char c) { h = (h ^ c) * 0x100000001b3ull; }
  void word(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) byte(static_cast<unsigned char>(v >> (8 * i)));
  }
  void text(std::string_view t) {
    word(t.size());
    for (unsigned char c : t) byte(c);
  }
  void number(double v) {
    byte('n');
    word(std::bit_cast<std::uint64_t>(v == 0.0 ? 0.0 : v));  // -0.0 is 0.0 to every reader
  }
  void node(const toml::node& n) {
    if (const auto* i = n.as_integer()) {
      const std::int64_t v = i->get();
      constexpr std::int64_t exact = std::int64_t{1} << 53;  // a double holds it exactly
      if (v > -exact && v < exact) return number(static_cast<double>(v));
      byte('i');
      return word(static_cast<std::uint64_t>(v));
    }
    if (const auto* f = n.as_floating_point()) return number(f->get());
    if (const auto* b = n.as_boolean()) return byte(b->get() ? 'T' : 'F');
    if (const auto* s = n.as_string()) {
      byte('s');
      return text(s->get());
    }
    if (const auto* a = n.as_array()) {
      byte('[');
      word(a->size());
      for (const toml::node& e : *a) node(e);
      return;
    }
    if (const auto* t = n.as_table()) {
      std::vector<std::pair<std::string_view, const toml::node*>> entries;
      for (const auto& [k, v] : *t) entries.emplace_back(k.str(), &v);
      std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      byte('{');
      word(entries.size());
      for (const auto& [k, v] : entries) {
        text(k);
        node(*v);
      }
      return;
    }
    std::ostringstream other;  // dates and times: as toml++ writes them
    n.visit([&](const auto& v) { other << v; });
    byte('d');
    text(other.str());
  }
};

}  // namespace

std::uint64_t value_hash(const toml::node& node) {
  NodeHash h;
  h.node(node);
  return h.h;
}

std::uint64_t values_hash(const ReadValues& values) {
  NodeHash h;
  for (const auto& [key, value] : values) {
    h.text(key);
    h.word(value);
  }
  return h.h;
}

Section::Section(const toml::table* table, std::string name, Overrides& overrides,
                 const Origin& origin, std::set<std::string>& known, KeysRead* read)
    : table_(table), name_(std::move(name)), overrides_(overrides), origin_(origin), known_(known), read_(read) {}

std::string Section::key_name(std::string_view key) const {
  return name_.empty() ? std::string(key) : name_ + "." + std::string(key);
}

Section Section::subsection(std::string_view key) {
  const toml::node* n = find(key);
  if (n && !n->is_table())
    fail(*n, "'" + key_name(key) + "' must be a table ([" + key_name(key) + "]), found " + describe(*n));
  return Section(n ? n->as_table() : nullptr, key_name(key), overrides_, origin_, known_, read_);
}

const toml::node* Section::find(std::string_view key) {
  const std::string full = key_name(key);
  known_.insert(full);
  local_.insert(std::string(key));
  const toml::node* o = overrides_.take(full);
  const toml::node* n = o ? o : table_ ? table_->get(key) : nullptr;
  // a sub-table's keys are read one by one (subsection): only the values themselves are kept
  if (n && read_ && !n->is_table() && !read_->values.contains(full)) {
    read_->values[full] = value_hash(*n);
    const toml::source_region& where = n->source();
    read_->places[full] = {where.path ? *where.path : origin_.file, static_cast<std::int64_t>(where.begin.line),
                           static_cast<std::int64_t>(where.begin.column)};
  }
  return n;
}

void Section::fail(std::string_view key, const std::string& message) {
  if (const toml::node* n = find(key)) fail_at(*n, origin_, message);
  if (table_) fail_at(*table_, origin_, message);
  throw InputError(origin_.file, 0, 0, message);
}

void Section::fail(const toml::node& node, const std::string& message) const {
  fail_at(node, origin_, message);
}

std::int64_t Section::integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                              std::int64_t hi) {
  return optional_integer(key, lo, hi).value_or(fallback);
}

std::optional<std::int64_t> Section::optional_integer(std::string_view key, std::int64_t lo,
                                                      std::int64_t hi) {
  const toml::node* n = find(key);
  if (!n) return std::nullopt;
  const std::string k = key_name(key);
  if (!n->is_integer()) fail(*n, k + ": expected an integer, found " + describe(*n));
  const std::int64_t v = *n->value<std::int64_t>();
  if (v < lo || v > hi)
    fail(*n, k + ": expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi) +
                 ", found " + std::to_string(v));
  return v;
}

double Section::number(std::string_view key, double fallback, double lo, double hi, bool lo_open) {
  const toml::node* n = find(key);
  if (!n) return fallback;
  const std::string k = key_name(key);
  if (!n->is_number()) fail(*n, k + ": expected a number, found " + describe(*n));
  const double v = *n->value<double>();
  if (!std::isfinite(v)) fail(*n, k + ": expected a finite number, found " + fmt_number(v));
  if ((lo_open ? !(v > lo) : !(v >= lo)) || v > hi)
    fail(*n, k + ": expected a number in " + (lo_open ? "(" : "[") + fmt_number(lo) + ", " +
                 fmt_number(hi) + "], found " + fmt_number(v));
  return v;
}

std::optional<double> Section::optional_number(std::string_view key, double lo, double hi) {
  if (!has(key)) return std::nullopt;
  return number(key, 0.0, lo, hi);
}

bool Section::boolean(std::string_view key, bool fallback) {
  return optional_boolean(key).value_or(fallback);
}

std::optional<bool> Section::optional_boolean(std::string_view key) {
  const toml::node* n = find(key);
  if (!n) return std::nullopt;
  if (!n->is_boolean()) fail(*n, key_name(key) + ": expected true or false, found " + describe(*n));
  return *n->value<bool>();
}

std::string Section::text(std::string_view key, std::string fallback) {
  const toml::node* n = find(key);
  if (!n) return fallback;
  if (!n->is_string()) fail(*n, key_name(key) + ": expected a string, found " + describe(*n));
  return std::string(*n->value<std::string_view>());
}

std::size_t Section::choice(std::string_view key, std::size_t fallback,
                            std::span<const std::string_view> choices) {
  const toml::node* n = find(key);
  if (!n) return fallback;
  std::string list;
  std::set<std::string> names;
  for (std::string_view c : choices) {
    list += (list.empty() ? "" : " | ") + std::string(c);
    names.insert(std::string(c));
  }
  if (!n->is_string())
    fail(*n, key_name(key) + ": expected one of " + list + ", found " + describe(*n));
  const std::string v(*n->value<std::string_view>());
  for (std::size_t i = 0; i < choices.size(); ++i)
    if (choices[i] == v) return i;
  std::string hint = did_you_mean(v, names);
  fail(*n, key_name(key) + ": expected one of " + list + ", found '" + shorten(v) + "'" + hint);
}

void Section::finish() const {
  if (!table_) return;
  for (const auto& [k, v] : *table_) {
    const std::string key(k.str());
    if (local_.contains(key)) continue;
    std::set<std::string> here;
    for (const std::string& s : local_) here.insert(s);
    std::string hint = did_you_mean(key, here);
    if (hint.empty()) hint = did_you_mean(key, known_);
    const std::string what = v.is_table() ? "unknown section [" + key_name(key) + "]"
                                          : "unknown key '" + key_name(key) + "'";
    fail_at(k.source(), origin_, what + hint);
  }
}

}  // namespace vipro::scene::detail
