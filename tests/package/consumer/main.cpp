// Loads a scene through the installed headers and library and prints what it holds.
#include <cstdio>

#include "vipro/scene/scene.hpp"

int main() {
  int unused_here = 0;  // a warning vipro's own build would reject: the package must not impose -Werror
  const vipro::scene::Model m = vipro::scene::load_string("[network]\nagents = 7\ndelay = 3\n", "consumer.toml");
  std::printf("%s: %d agents, delay %d\n", m.name.c_str(), static_cast<int>(m.consensus.agents()),
              static_cast<int>(m.consensus.delay()));
  return 0;
}
