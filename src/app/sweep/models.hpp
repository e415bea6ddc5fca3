#pragma once
// vipro sweep's models: the scene text read once, each run's model from the base overrides plus the
// run's values. Seeds only redraw x(0), so each combination of the other keys is parsed once and
// reseeded per seed (parsing costs about twice a 2000-step run of the ring of 6). Thread-safe.

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "plan.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::app::sweep {

class Models {
 public:
  // scene: a file (InputError if it cannot be read) or empty for the built-in default
  Models(const std::string& scene, std::vector<std::string> base_overrides, const Plan& plan);
  scene::Model load(const std::vector<std::string>& values) const;  // parsed from scratch
  scene::Model model_for(const std::vector<std::string>& values);  // cached parse, reseeded
  // every distinct listed value parsed once, alone, so a value the key cannot take is reported
  // before any run (a range of seeds that only redraw x(0): its ends); Stopped when asked to stop.
  // A value the key takes but whose scene the loader refuses (its random starts inside an
  // obstacle) is left to its runs, which are refused rows (Record::refused).
  void validate_each_value() const;
  // the first run whose scene the loader accepts, and its model (for the header, the name and the
  // warnings); when it refuses every run, the first run's InputError, so a sweep of nothing but
  // refusals is bad input and writes nothing
  std::pair<std::int64_t, scene::Model> first_accepted() const;
  const std::string& text() const { return text_; }      // the scene file's text ("" for the default)
  const std::string& source() const { return source_; }

 private:
  scene::Model parse(const std::vector<std::string>& sets) const;  // the scene with these overrides
  std::optional<std::string> refusal(const std::vector<std::string>& sets) const;  // parse's InputError, if any
  std::vector<std::string> values_to_check(std::size_t k, const scene::Model* first_seed_model) const;
  std::string text_, source_;
  bool default_scene_;
  std::vector<std::string> base_;
  const Plan& plan_;
  std::int64_t seed_index_;
  std::mutex mutex_;
  std::map<std::vector<std::string>, std::shared_ptr<const scene::Model>> cache_;
};

}  // namespace vipro::app::sweep
