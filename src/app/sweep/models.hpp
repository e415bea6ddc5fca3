#pragma once
// vipro sweep's models: the scene text read once, each run's model from the base overrides plus the
// run's values. Seeds only redraw x(0), so each combination of the other keys is parsed once and
// reseeded per seed (parsing costs about twice a 2000-step run of the ring of 6). Thread-safe.

#include <map>
#include <memory>
#include <mutex>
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
  // every distinct listed value parsed once, alone, so a bad value is reported before any run (a
  // range of seeds that only redraw x(0): its ends); Stopped when asked to stop
  void validate_each_value() const;
  const std::string& text() const { return text_; }      // the scene file's text ("" for the default)
  const std::string& source() const { return source_; }

 private:
  scene::Model parse(const std::vector<std::string>& sets) const;  // the scene with these overrides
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
