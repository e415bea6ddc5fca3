#pragma once
// vipro sweep, the plan: the Cartesian product of the --vary lists, run r's values, and the
// option lists' syntax. Pure: no file, no scene.

#include <cstdint>
#include <string>
#include <vector>

namespace vipro::app::sweep {

// One --vary list, its values made on demand: a range of 10^7 seeds is its ends, not 10^7 strings,
// so a plan costs nothing until a run asks for its values.
class ValueList {
 public:
  static ValueList listed(std::vector<std::string> items);               // as written
  static ValueList counted(long long lo, long long hi);                  // lo, lo + 1, ..., hi
  static ValueList stepped(double lo, double step, std::int64_t count);  // lo + i step, i < count
  static ValueList spaced(double lo, double hi, std::int64_t count);     // count values, lo to hi
  std::size_t size() const;
  std::string operator[](std::size_t i) const;
  bool is_range() const { return kind_ != Kind::listed; }  // numbers of one kind from [0] to [size - 1]
  bool is_whole_range() const { return kind_ == Kind::counted; }  // every whole number from [0] to [size - 1]

 private:
  enum class Kind { listed, counted, stepped, spaced };
  Kind kind_ = Kind::listed;
  std::vector<std::string> items_;
  double lo_ = 0, hi_ = 0, step_ = 0;
  std::int64_t count_ = 0;
};

struct Plan {
  std::vector<std::string> keys;        // in --vary order
  std::vector<ValueList> values;        // per key, as --set values
  std::vector<std::string> spellings;   // per key, the LIST as written (for messages)
  std::int64_t runs = 0;                // product of the list lengths
  // the values of run `run`: the last --vary varies fastest
  std::vector<std::string> assignment(std::int64_t run) const;
  // the position of a key, or -1
  std::int64_t key_index(const std::string& key) const;
};

// KEY=LIST arguments -> the plan (InputError at the argument's position); LIST is LO:HI (whole
// numbers, inclusive), LO:HI:step=S (LO, LO + S, ... up to HI), LO:HI:N or LO:HI:n=N (N values
// evenly spaced, inclusive) or a comma-separated list. The run count (at most 10^8) is checked
// from the lists' lengths, before any value is made.
Plan make_plan(const std::vector<std::string>& vary);
ValueList value_list(const std::string& list, const std::string& where, std::size_t offset);
std::vector<std::string> expand_values(const std::string& list, const std::string& where, std::size_t offset);

}  // namespace vipro::app::sweep
