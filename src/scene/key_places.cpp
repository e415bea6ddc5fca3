// Refusals made after a scene is loaded, at the key that causes them (scene.hpp: error_at): the
// loader's own errors point at the node they are about; analyze's refusals come later, from the
// model, and point where the loader saw the key (Model::key_places).
#include "vipro/scene/scene.hpp"

namespace vipro::scene {

InputError error_at(const Model& model, std::span<const std::string_view> keys, const std::string& message) {
  for (const std::string_view key : keys)
    if (const auto it = model.key_places.find(std::string(key)); it != model.key_places.end())
      return InputError(it->second.file, it->second.line, it->second.column, message);
  return InputError(model.source, 0, 0, message);
}

}  // namespace vipro::scene
