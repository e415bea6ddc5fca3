// Model::values_fingerprint, what a split run's ranks compare: the scene by value, not by text.
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "vipro/scene/scene.hpp"

using namespace vipro;

namespace {

std::uint64_t of(const std::string& text, const std::vector<std::string>& sets = {}) {
  return scene::load_string(text, "v.toml", sets, scene::Purpose::no_files).values_fingerprint;
}

}  // namespace

TEST_CASE("values_fingerprint: layout, comments, key order and number spelling do not count, values do", "[scene]") {
  const std::string plain = "seed = 8\nsteps = 40\n[network]\nagents = 4\ndelay = 3\n[gain]\nmode = \"constant\"\nvalue = 0.5\n";
  const std::string spelled = "# the same scene\nsteps=40\nseed = 0x8\n\n[gain]\nvalue = 5e-1\nmode = 'constant'\n"
                              "[network]\ndelay = +3 # steps\nagents = 4\n";
  CHECK(of(plain) == of(spelled));
  // a --set holds what the file would
  const std::string unset = "steps = 40\n[network]\nagents = 4\ndelay = 3\n[gain]\nmode = \"constant\"\nvalue = 0.5\n";
  CHECK(of(unset, {"seed=8"}) == of(plain));
  CHECK(of(unset, {"seed = 0o10"}) == of(plain));
  CHECK(of(plain, {"gain.value=0.50"}) == of(plain));
  // another value is another scene, in the file or from --set
  CHECK(of(plain, {"seed=9"}) != of(plain));
  CHECK(of(plain, {"gain.value=0.25"}) != of(plain));
  CHECK(of(plain + "[physics]\nenabled = false\n") != of(plain));
  CHECK(of(unset) != of(plain));  // seed left at its default, 302
  // arrays and tables by their elements: [[network.link]] entries in any key order
  const std::string link = "[network]\nagents = 4\ntopology = \"path\"\n[[network.link]]\n";
  CHECK(of(link + "from = 0\nto = 1\ndelay = 4\n") == of(link + "delay = 4\nto = 1\nfrom = 0\n"));
  CHECK(of(link + "from = 0\nto = 1\ndelay = 4\n") != of(link + "from = 1\nto = 0\ndelay = 4\n"));
}
