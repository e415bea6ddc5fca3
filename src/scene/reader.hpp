#pragma once
// Typed, position-aware access to one TOML table, with --set overrides layered on top.
// Internal to the scene module: the rest of vipro never sees toml++.

#include <toml++/toml.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vipro/scene/scene.hpp"

namespace vipro::scene::detail {

// --set KEY=VALUE arguments, parsed and flattened to their leaves ("network.delay" -> node).
class Overrides {
 public:
  explicit Overrides(std::span<const std::string> args);
  const toml::node* take(const std::string& dotted);  // marks it used
  // throws InputError for the first override no section asked for
  void check_all_used(const std::set<std::string>& known) const;

 private:
  std::vector<std::unique_ptr<toml::table>> storage_;
  std::map<std::string, const toml::node*> leaves_;
  std::set<std::string> used_;
};

// Where errors point when there is no node: the file itself, or a section header.
struct Origin {
  std::string file;
};

[[noreturn]] void fail_at(const toml::source_region& where, const Origin& origin,
                          const std::string& message);
[[noreturn]] void fail_at(const toml::node& node, const Origin& origin, const std::string& message);

std::string describe(const toml::node& node);  // "an integer (3)", "a string ('rng')"
std::string did_you_mean(std::string_view word, const std::set<std::string>& candidates);

// what a scene's keys hold, by value: per key read, a hash of the node it read (an override's or
// the file's) with integers and floats alike by their double's bits where that is exact, strings,
// booleans, arrays and tables element by element (keys sorted). Two texts that differ only in
// layout, comments, key order or how a number is written (8, +8, 0x8; 0.5, 5e-1) read the same.
using ReadValues = std::map<std::string, std::uint64_t>;
std::uint64_t value_hash(const toml::node& node);
// one hash of every key and its value's hash, in key order
std::uint64_t values_hash(const ReadValues& values);

// what each key read held (values) and where it was given (places: Model::key_places)
struct KeysRead {
  ReadValues values;
  std::map<std::string, KeyPlace> places;
};

class Section {
 public:
  // table may be null (section absent); name is "" for the top level; read, when given, gets every
  // key found (find), its value's hash and where it was given
  Section(const toml::table* table, std::string name, Overrides& overrides, const Origin& origin,
          std::set<std::string>& known, KeysRead* read = nullptr);

  const std::string& name() const { return name_; }
  const std::string& origin_file() const { return origin_.file; }  // the scene file (or "<default>")
  std::string key_name(std::string_view key) const;  // "network.delay"

  // the node for key, an override first; registers key as known
  const toml::node* find(std::string_view key);
  // the sub-table at key ([physics.map]) as a section of its own (absent: a section without a
  // table, whose keys can still come from --set); call its finish() too
  Section subsection(std::string_view key);
  bool has(std::string_view key) { return find(key) != nullptr; }
  bool present() const { return table_ != nullptr; }  // the table is in the file

  std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t lo, std::int64_t hi);
  double number(std::string_view key, double fallback, double lo, double hi, bool lo_open = false);
  bool boolean(std::string_view key, bool fallback);
  std::string text(std::string_view key, std::string fallback);
  // one of `choices`; returns its index
  std::size_t choice(std::string_view key, std::size_t fallback,
                     std::span<const std::string_view> choices);
  std::optional<std::int64_t> optional_integer(std::string_view key, std::int64_t lo, std::int64_t hi);
  std::optional<double> optional_number(std::string_view key, double lo, double hi);
  std::optional<bool> optional_boolean(std::string_view key);

  [[noreturn]] void fail(std::string_view key, const std::string& message);  // at key, or section
  [[noreturn]] void fail(const toml::node& node, const std::string& message) const;
  // unknown keys of the table -> InputError with a suggestion
  void finish() const;

 private:
  const toml::table* table_;
  std::string name_;
  Overrides& overrides_;
  const Origin& origin_;
  std::set<std::string>& known_;
  KeysRead* read_;
  std::set<std::string> local_;  // keys asked for in this section
};

}  // namespace vipro::scene::detail
