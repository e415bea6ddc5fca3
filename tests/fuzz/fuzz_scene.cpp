// libFuzzer target: bytes -> scene text and --set arguments -> parse -> validate -> Model.
// The input is the scene text, then optional --set arguments each after a NUL byte. Every input
// must either give a Model or throw vipro::InputError; anything else (a crash, another exception,
// a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vipro/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = all.find('\0');
  const std::string_view text = all.substr(0, nul);
  std::vector<std::string> sets;
  for (std::size_t at = nul; at != std::string_view::npos && at < all.size();) {
    const std::size_t next = all.find('\0', at + 1);
    sets.emplace_back(all.substr(at + 1, next == std::string_view::npos ? std::string_view::npos : next - at - 1));
    at = next;
  }
  // keep every accepted scene small: the loader's own memory guard does the refusing
  sets.emplace_back("memory_limit_gib=0.25");
  try {
    const vipro::scene::Model m = vipro::scene::load_string(text, "fuzz.toml", sets);
    (void)m;
  } catch (const vipro::InputError&) {
  }
  return 0;
}
