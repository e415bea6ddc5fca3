#include "plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vipro/core/stop.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/scene/error.hpp"

namespace vipro::app::sweep {

ValueList ValueList::listed(std::vector<std::string> items) {
  ValueList v;
  v.items_ = std::move(items);
  return v;
}

ValueList ValueList::counted(long long lo, long long hi) {
  ValueList v;
  v.kind_ = Kind::counted;
  v.lo_ = static_cast<double>(lo), v.count_ = hi - lo + 1;
  return v;
}

ValueList ValueList::stepped(double lo, double step, std::int64_t count) {
  ValueList v;
  v.kind_ = Kind::stepped;
  v.lo_ = lo, v.step_ = step, v.count_ = count;
  return v;
}

ValueList ValueList::spaced(double lo, double hi, std::int64_t count) {
  ValueList v;
  v.kind_ = Kind::spaced;
  v.lo_ = lo, v.hi_ = hi, v.count_ = count;
  return v;
}

std::size_t ValueList::size() const {
  return kind_ == Kind::listed ? items_.size() : static_cast<std::size_t>(count_);
}

// each value from its index (LO + i S, not a running sum); whole numbers print as such
std::string ValueList::operator[](std::size_t i) const {
  const auto at = static_cast<double>(i);
  std::string s;
  switch (kind_) {
    case Kind::listed: return items_[i];
    case Kind::counted: return std::to_string(static_cast<long long>(lo_) + static_cast<long long>(i));
    case Kind::stepped: {
      const double v = lo_ + at * step_;
      if (lo_ == std::floor(lo_) && step_ == std::floor(step_)) return std::to_string(static_cast<long long>(v));
      io::append_number(s, v);
      return s;
    }
    case Kind::spaced:
      io::append_number(s, count_ == 1 ? lo_ : lo_ + (hi_ - lo_) * at / static_cast<double>(count_ - 1));
      return s;
  }
  return s;
}

namespace {

// What is wrong with a range whose parts read as numbers: the generic "expected LO:HI ..." would
// not say which part to change.
std::string range_problem(double lo, double hi, bool whole, long long n) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return "LO and HI must be finite numbers";
  if (hi < lo) return "LO is above HI: write the smaller end first (LO:HI)";
  if (!whole && (n < 1 || n > 10'000'000)) return "LO:HI:N needs a count N from 1 to 10^7";
  if (lo != std::floor(lo) || hi != std::floor(hi))
    return "LO:HI takes whole ends; between fractional ends give a count or a step (LO:HI:n=N, LO:HI:step=S)";
  return "LO:HI gives at most 10^7 values";
}

}  // namespace

ValueList value_list(const std::string& list, const std::string& where, std::size_t offset) {
  if (list.find(':') != std::string::npos && list.find(',') == std::string::npos && list.find('[') == std::string::npos) {
    double lo = 0, hi = 0, step = 0;
    long long n = 0;
    char tail = 0;
    int used = 0;
    // LO:HI:step=S, the values a step S apart up to HI (within a millionth of a step, so
    // 0:1:step=0.1 ends at 1)
    if (std::sscanf(list.c_str(), "%lf:%lf:step=%lf%n", &lo, &hi, &step, &used) == 3 &&
        used == static_cast<int>(list.size())) {
      if (!(step > 0.0) || !std::isfinite(lo) || !std::isfinite(hi) || hi < lo || (hi - lo) / step > 1e7)
        throw InputError(where, 1, static_cast<std::int64_t>(offset) + 1,
                         "LO:HI:step=S needs LO <= HI and a step S > 0 that gives at most 10^7 values");
      const double last = std::floor((hi - lo) / step * (1.0 + 1e-12) + 1e-6);
      return ValueList::stepped(lo, step, static_cast<std::int64_t>(last) + 1);
    }
    const bool named = std::sscanf(list.c_str(), "%lf:%lf:n=%lld%n", &lo, &hi, &n, &used) == 3 &&
                       used == static_cast<int>(list.size());
    const int got = named ? 3 : std::sscanf(list.c_str(), "%lf:%lf:%lld%c", &lo, &hi, &n, &tail);
    // LO:HI is whole only when nothing follows HI ("0:8:step=x" is no range of 0..8)
    int whole_used = 0;
    const bool whole = got == 2 && std::sscanf(list.c_str(), "%lf:%lf%n", &lo, &hi, &whole_used) == 2 &&
                       whole_used == static_cast<int>(list.size());
    if (whole && lo == std::floor(lo) && hi == std::floor(hi) && hi >= lo && hi - lo < 1e7)
      return ValueList::counted(static_cast<long long>(lo), static_cast<long long>(hi));
    if (got == 3 && n >= 1 && n <= 10'000'000 && hi >= lo && std::isfinite(lo) && std::isfinite(hi))
      return ValueList::spaced(lo, hi, n);
    if (whole || got == 3)  // a range that reads, with ends or a count that do not make one
      throw InputError(where, 1, static_cast<std::int64_t>(offset) + 1, range_problem(lo, hi, whole, n));
    throw InputError(where, 1, static_cast<std::int64_t>(offset) + 1,
                     "expected LO:HI (whole numbers, inclusive), LO:HI:step=S (a step S apart), LO:HI:N or "
                     "LO:HI:n=N (N values, evenly spaced), or a comma-separated list");
  }
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw InputError(where, 1, static_cast<std::int64_t>(offset + start) + 1, "empty value in the list");
    out.push_back(item);
    if (out.size() % 65536 == 0) stop::throw_if_requested();  // a list of 10^7 values takes a while
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return ValueList::listed(std::move(out));
}

std::vector<std::string> expand_values(const std::string& list, const std::string& where, std::size_t offset) {
  const ValueList values = value_list(list, where, offset);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < values.size(); ++i) out.push_back(values[i]);
  return out;
}

Plan make_plan(const std::vector<std::string>& vary) {
  Plan p;
  for (std::size_t i = 0; i < vary.size(); ++i) {
    const std::string& v = vary[i];
    const std::string where = "--vary[" + std::to_string(i + 1) + "] '" + v + "'";
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError(where, 1, 1, "expected KEY=LIST, for example seed=0:999");
    const std::string key = v.substr(0, eq);
    if (std::find(p.keys.begin(), p.keys.end(), key) != p.keys.end())
      throw InputError(where, 1, 1, "the key '" + key + "' is varied twice");
    p.keys.push_back(key);
    p.spellings.push_back(v.substr(eq + 1));
    p.values.push_back(value_list(v.substr(eq + 1), where, eq + 1));
  }
  p.runs = 1;
  for (const auto& vals : p.values) {
    if (p.runs > 100'000'000 / static_cast<std::int64_t>(vals.size()))
      throw InputError("--vary", 0, 0, "more than 10^8 runs: narrow the lists");
    p.runs *= static_cast<std::int64_t>(vals.size());
  }
  return p;
}

std::vector<std::string> Plan::assignment(std::int64_t run) const {
  std::vector<std::string> out(keys.size());
  for (std::size_t k = keys.size(); k-- > 0;) {  // the last --vary varies fastest
    const auto n = static_cast<std::int64_t>(values[k].size());
    out[k] = values[k][static_cast<std::size_t>(run % n)];
    run /= n;
  }
  return out;
}

std::int64_t Plan::key_index(const std::string& key) const {
  const auto it = std::find(keys.begin(), keys.end(), key);
  return it == keys.end() ? -1 : static_cast<std::int64_t>(it - keys.begin());
}

}  // namespace vipro::app::sweep
