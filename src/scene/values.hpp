#pragma once
// Internal: reading arrays and list entries of a scene section, with errors at their positions.

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "reader.hpp"
#include "vipro/core/graph.hpp"

namespace vipro::scene::detail {

// a key that makes sense for one topology only: an error at it for any other
void only_for(Section& s, std::string_view key, core::Topology actual, std::string_view wanted);
std::vector<double> read_numbers(Section& s, const toml::array& arr, const std::string& what);
const toml::array& expect_array(Section& s, const toml::node& n, const std::string& what);
// the keys of an entry of a [[...]] list: anything else is an error at its position
void check_keys(const toml::table& t, std::string_view what, std::initializer_list<std::string_view> allowed);

}  // namespace vipro::scene::detail
