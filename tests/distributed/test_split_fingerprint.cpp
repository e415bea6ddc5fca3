// SplitRank::fingerprint (src/app/split_run.cpp): after a split run rank 0 loads the scene again
// for metrics.json and graph.csv, and refuses to write them when that load is not the graph that
// ran. A file rewired with the same number of links and the same weights must be told apart.
#include <catch2/catch.hpp>

#include "split_rank.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;

namespace {

scene::Model custom(const std::string& edges, const std::string& more = "") {
  const std::string text = "[network]\ntopology = \"custom\"\nedges = " + edges + "\n" + more +
                           "[physics]\nenabled = false\n[render]\nenabled = false\n";
  return scene::load_string(text, "fingerprint.toml");
}

}  // namespace

TEST_CASE("split fingerprint: the same scene gives the same, a rewired one another") {
  const std::string ring = "[[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0]]";
  // six undirected links as the ring, the same weights, 0-1 and 2-3 made 0-2 and 1-3
  const std::string rewired = "[[0, 2], [1, 3], [1, 2], [3, 4], [4, 5], [5, 0]]";
  const auto f = app::SplitRank::fingerprint(custom(ring));
  CHECK(app::SplitRank::fingerprint(custom(ring)) == f);
  CHECK(app::SplitRank::fingerprint(custom(rewired)) != f);
  CHECK(app::SplitRank::fingerprint(custom("[[0, 1], [1, 2, 0.5], [2, 3], [3, 4], [4, 5], [5, 0, 1.5]]")) != f);
}
