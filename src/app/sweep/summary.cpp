#include "summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace vipro::app::sweep {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

namespace {

struct Group {
  std::int64_t count = 0, converged = 0, settled = 0, expected = 0, expected_settled = 0, failed = 0;  // failed: unstable or diverged
  std::int64_t judged = 0;  // runs whose scene expects something
  std::vector<double> hit, set;
};

std::string short_number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string fraction(std::int64_t part, std::int64_t whole) {
  return short_number(static_cast<double>(part) / static_cast<double>(whole));
}

}  // namespace

std::string summary_csv(const Plan& plan, const std::vector<Record>& records) {
  std::vector<std::size_t> group_keys;  // every key but the seed
  for (std::size_t k = 0; k < plan.keys.size(); ++k)
    if (plan.keys[k] != "seed") group_keys.push_back(k);
  std::map<std::string, Group> groups;
  std::vector<std::string> order;
  for (const Record& r : records) {
    std::string key;
    for (std::size_t k : group_keys) key += (key.empty() ? "" : ",") + r.values[k];
    if (!groups.count(key)) order.push_back(key);
    Group& g = groups[key];
    ++g.count;
    if (r.first_hit) ++g.converged, g.hit.push_back(static_cast<double>(*r.first_hit));
    if (r.settled) ++g.settled, g.set.push_back(static_cast<double>(*r.settled));
    g.failed += r.failed;
    g.judged += r.judged;
    g.expected += r.judged && r.expected;
    g.expected_settled += r.judged && r.expected_if_settled;
  }
  std::string out;
  for (std::size_t k : group_keys) out += plan.keys[k] + ",";
  out += "runs,converged,settled,first_hit_p10,first_hit_median,first_hit_p90,settled_p10,settled_median,"
         "settled_p90,unstable,expected,expected_if_settled\n";
  auto q = [](const std::vector<double>& v, double x) {
    const double value = quantile(v, x);
    return std::isnan(value) ? std::string() : short_number(value);
  };
  for (const auto& key : order) {
    const Group& g = groups[key];
    out += (key.empty() ? "" : key + ",") + std::to_string(g.count) + "," + fraction(g.converged, g.count) + "," +
           fraction(g.settled, g.count) + "," + q(g.hit, 0.1) + "," + q(g.hit, 0.5) + "," + q(g.hit, 0.9) + "," +
           q(g.set, 0.1) + "," + q(g.set, 0.5) + "," + q(g.set, 0.9) + "," + fraction(g.failed, g.count) + "," +
           (g.judged ? fraction(g.expected, g.judged) + "," + fraction(g.expected_settled, g.judged) : std::string(",")) +
           "\n";
  }
  return out;
}

}  // namespace vipro::app::sweep
