#pragma once
// vipro sweep, the plan: the Cartesian product of the --vary lists, run r's values, and the
// option lists' syntax. Pure: no file, no scene.

#include <cstdint>
#include <string>
#include <vector>

namespace vipro::app::sweep {

struct Plan {
  std::vector<std::string> keys;                 // in --vary order
  std::vector<std::vector<std::string>> values;  // per key, as --set values
  std::vector<std::string> spellings;            // per key, the LIST as written (for messages)
  std::int64_t runs = 0;                         // product of the list lengths
  // the values of run `run`: the last --vary varies fastest
  std::vector<std::string> assignment(std::int64_t run) const;
  // the position of a key, or -1
  std::int64_t key_index(const std::string& key) const;
};

// KEY=LIST arguments -> the plan (InputError at the argument's position); LIST is LO:HI (whole
// numbers, inclusive), LO:HI:step=S (LO, LO + S, ... up to HI), LO:HI:N or LO:HI:n=N (N values
// evenly spaced, inclusive) or a comma-separated list
Plan make_plan(const std::vector<std::string>& vary);
std::vector<std::string> expand_values(const std::string& list, const std::string& where, std::size_t offset);

}  // namespace vipro::app::sweep
