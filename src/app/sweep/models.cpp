#include "models.hpp"

#include <algorithm>

#include <optional>
#include <set>
#include <utility>

#include "vipro/core/stop.hpp"
#include "vipro/scene/scene_file.hpp"

namespace vipro::app::sweep {

Models::Models(const std::string& scene, std::vector<std::string> base_overrides, const Plan& plan)
    : source_(scene.empty() ? "<default>" : scene), default_scene_(scene.empty()), base_(std::move(base_overrides)),
      plan_(plan), seed_index_(plan.key_index("seed")) {
  if (!default_scene_) text_ = scene::read_scene_text(scene);  // /dev/zero or a FIFO: refused, not read forever
}

scene::Model Models::parse(const std::vector<std::string>& sets) const {
  // a sweep writes a CSV row per run, none of a run's files: output_limit_gib is not asked
  constexpr scene::Purpose no_files = scene::Purpose::no_files;
  return default_scene_ ? scene::load_default(sets, no_files) : scene::load_string(text_, source_, sets, no_files);
}

scene::Model Models::load(const std::vector<std::string>& values) const {
  std::vector<std::string> sets = base_;
  for (std::size_t k = 0; k < plan_.keys.size(); ++k) sets.push_back(plan_.keys[k] + "=" + values[k]);
  return parse(sets);
}

scene::Model Models::model_for(const std::vector<std::string>& values) {
  if (seed_index_ < 0) return load(values);
  const auto seed_at = static_cast<std::size_t>(seed_index_);
  std::vector<std::string> rest = values;
  rest[seed_at] = plan_.values[seed_at][0];
  std::shared_ptr<const scene::Model> base_model;
  {
    std::lock_guard lock(mutex_);
    auto it = cache_.find(rest);
    if (it != cache_.end()) {
      if (!it->second) return load(values);
      base_model = it->second;
    }
  }
  if (!base_model) {
    // the first seed's scene refused (its starts inside an obstacle): every seed is loaded whole
    try {
      base_model = std::make_shared<const scene::Model>(load(rest));
    } catch (const InputError&) {
      base_model = nullptr;
    }
    std::lock_guard lock(mutex_);
    cache_.emplace(rest, base_model);
  }
  if (!base_model) return load(values);
  auto again = scene::reseed(*base_model, static_cast<std::uint32_t>(std::stoull(values[seed_at])));
  return again ? std::move(*again) : load(values);
}

namespace {

// "123" or "-7" as its value; anything else (a sign '+', a '_', a float, a word, too many digits)
// is no plain whole number, and is parsed as the loader reads it
std::optional<long long> plain_whole_number(const std::string& v) {
  const std::size_t digits_from = !v.empty() && v[0] == '-' ? 1 : 0;
  if (v.size() == digits_from || v.size() - digits_from > 18) return std::nullopt;
  for (std::size_t i = digits_from; i < v.size(); ++i)
    if (v[i] < '0' || v[i] > '9') return std::nullopt;
  if (v.size() - digits_from > 1 && v[digits_from] == '0') return std::nullopt;  // TOML has no leading zeros
  return std::stoll(v);
}

}  // namespace

// the values of key k that validation parses: each distinct value once; of a range of seeds, when
// the scene's graph does not depend on the seed, only its two ends (a seed then only redraws x(0)
// and the links' draws, so every whole number between two valid seeds is one too)
std::vector<std::string> Models::values_to_check(std::size_t k, const scene::Model* first_seed_model) const {
  const ValueList& list = plan_.values[k];
  const bool seed_only_redraws = first_seed_model && !first_seed_model->graph_uses_seed;
  // (only a range of whole numbers: LO:HI:N and LO:HI:step=S can fall between them, 0:8:10 gives 0.888…)
  if (list.is_whole_range() && seed_only_redraws) return {list[list.size() - 1]};  // the first end is first_seed_model's
  std::vector<std::string> out;
  std::set<std::string> seen;
  // a listed run of seeds (vipro.sweep's list of 10^6 seeds) likewise: its smallest and largest
  // whole numbers stand for the rest, and only the other spellings are parsed one by one
  std::optional<std::pair<long long, std::string>> lowest, highest;
  for (std::size_t i = 0; i < list.size(); ++i) {
    stop::throw_if_requested();  // 10^7 seeds of a random graph are 10^7 graphs to draw
    std::string v = list[i];
    if (const auto whole = seed_only_redraws ? plain_whole_number(v) : std::nullopt) {
      if (!lowest || *whole < lowest->first) lowest.emplace(*whole, v);
      if (!highest || *whole > highest->first) highest.emplace(*whole, v);
      continue;
    }
    if (seen.insert(v).second) out.push_back(std::move(v));
  }
  for (const auto* end : {&lowest, &highest})
    if (*end && seen.insert((*end)->second).second) out.push_back((*end)->second);
  return out;
}

void Models::validate_each_value() const {
  // the value goes in as the last override; an error there is the --vary's, and says so
  const std::string label = "--set[" + std::to_string(base_.size() + 1) + "]";
  for (std::size_t k = 0; k < plan_.keys.size(); ++k) {
    auto check = [&](const std::string& v) {
      std::vector<std::string> sets = base_;
      sets.push_back(plan_.keys[k] + "=" + v);
      try {
        return std::optional<scene::Model>(parse(sets));  // asks the stop check when done (scene::load_string)
      } catch (const InputError& e) {
        if (e.file().rfind(label, 0) != 0) return std::optional<scene::Model>();  // the scene's refusal: the runs'
        std::string why = e.message();
        // the trap: LO:HI:N reads N as a count, and a whole-number key then gets fractions
        if (why.find("expected an integer") != std::string::npos && plan_.spellings[k].find("step=") == std::string::npos &&
            std::count(plan_.spellings[k].begin(), plan_.spellings[k].end(), ':') == 2)
          why += " (LO:HI:N gives N evenly spaced values; for values a step apart write LO:HI:step=S, as in " +
                 plan_.keys[k] + "=0:80:step=10)";
        throw InputError("--vary[" + std::to_string(k + 1) + "] " + plan_.keys[k] + ", value '" + v + "'", 0, 0, why);
      }
    };
    const ValueList& list = plan_.values[k];
    if (static_cast<std::int64_t>(k) == seed_index_) {
      const std::optional<scene::Model> first_seed = check(list[0]);
      if (!first_seed) {  // refused with this seed: what the seed redraws is unknown, its last value stands for the rest
        if (list.size() > 1) check(list[list.size() - 1]);
        continue;
      }
      for (const std::string& v : values_to_check(k, &*first_seed)) check(v);
    } else {
      for (const std::string& v : values_to_check(k, nullptr)) check(v);
    }
  }
}

std::optional<std::string> Models::refusal(const std::vector<std::string>& sets) const {
  try {
    parse(sets);
    return std::nullopt;
  } catch (const InputError& e) {
    return std::string(e.what());
  }
}

std::pair<std::int64_t, scene::Model> Models::first_accepted() const {
  std::optional<InputError> first_refusal;
  // a refusal the plan's values do not change (a file that is no TOML): the scene without them,
  // the first run and the last all refused in the same words; no need to try every run
  if (plan_.runs > 2) {
    std::vector<std::string> last = base_;
    const auto values = plan_.assignment(plan_.runs - 1);
    for (std::size_t k = 0; k < plan_.keys.size(); ++k) last.push_back(plan_.keys[k] + "=" + values[k]);
    const auto without = refusal(base_);
    if (without && without == refusal(last)) try {
        load(plan_.assignment(0));
      } catch (const InputError& e) {
        if (std::string(e.what()) == *without) throw;
      }
  }
  for (std::int64_t run = 0; run < plan_.runs; ++run) {
    stop::throw_if_requested();
    try {
      return {run, load(plan_.assignment(run))};
    } catch (const InputError& e) {
      if (!first_refusal) first_refusal = e;
    }
  }
  if (!first_refusal) throw InputError(source_, 0, 0, "the sweep has no runs");
  if (plan_.runs > 1)
    throw InputError(first_refusal->file(), first_refusal->line(), first_refusal->column(),
                     first_refusal->message() + " (and the scene of every other run of the sweep is refused too)");
  throw *first_refusal;
}

}  // namespace vipro::app::sweep
