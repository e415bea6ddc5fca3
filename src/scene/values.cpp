#include "values.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::scene::detail {

void only_for(Section& s, std::string_view key, core::Topology actual, std::string_view wanted) {
  if (s.has(key) && core::to_string(actual) != wanted)
    s.fail(key, s.key_name(key) + " applies to topology = \"" + std::string(wanted) +
                    "\" only (this scene's topology is \"" + std::string(core::to_string(actual)) +
                    "\")");
}

std::vector<double> read_numbers(Section& s, const toml::array& arr, const std::string& what) {
  std::vector<double> out;
  out.reserve(arr.size());
  for (const toml::node& v : arr) {
    if (!v.is_number()) s.fail(v, what + ": expected a number, found " + describe(v));
    const double d = *v.value<double>();
    if (!std::isfinite(d)) s.fail(v, what + ": expected a finite number");
    out.push_back(d);
  }
  return out;
}

const toml::array& expect_array(Section& s, const toml::node& n, const std::string& what) {
  if (!n.is_array()) s.fail(n, what + ": expected an array, found " + describe(n));
  return *n.as_array();
}

void check_keys(const toml::table& t, std::string_view what, std::initializer_list<std::string_view> allowed) {
  for (const auto& [key, v] : t) {
    if (std::find(allowed.begin(), allowed.end(), key.str()) != allowed.end()) continue;
    std::string list;
    for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    fail_at(key.source(), Origin{""},
                    std::string(what) + ": unknown key '" + std::string(key.str()) + "' (expected " + list + ")");
  }
}

}  // namespace vipro::scene::detail
