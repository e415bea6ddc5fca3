#pragma once
// What a sweep is: vipro's version, the scene (its name and a hash of its text), every --set, every
// --vary and --with-physics, one line each. It is written beside the partial file when a sweep
// starts (OUT.partial.fingerprint) and kept beside the finished CSV (OUT.fingerprint), so that
// --resume continues only the same sweep and the CSV says how it was made.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vipro::app::sweep {

struct Fingerprint {
  std::vector<std::string> lines;  // "vipro 0.1.0", "scene <source> <hash>", "set K=V", "vary K=L", "physics on"

  static Fingerprint of(const std::string& scene_source, const std::string& scene_text,
                        const std::vector<std::string>& sets, const std::vector<std::string>& vary, bool physics);
  std::string text() const;  // the lines, each ending in a newline
  static std::optional<Fingerprint> read(const std::filesystem::path& file);
  // "" when the same; otherwise what differs, in words ("--set network.delay=20 was not given before")
  std::string difference(const Fingerprint& earlier) const;
};

}  // namespace vipro::app::sweep
