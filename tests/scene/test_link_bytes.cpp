// What a link costs per exchange kind (src/scene/link_bytes.cpp), its arithmetic written out here
// array by array, and the disk's link limit (network.max_links) the loader derives from it. The
// figures against the peak RSS are tools/link-bytes-rss.py's measurement (docs/limits.md), not a test.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "../../src/scene/budget.hpp"
#include "vipro/core/history.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;
using scene::detail::link_bytes;
using scene::detail::LinkKind;

TEST_CASE("link_bytes: a fixed graph's link, its windowed and its general exchange") {
  CHECK(link_bytes({.kind = LinkKind::graph}) == 40.0);
  CHECK(link_bytes({.kind = LinkKind::windowed, .window = 9}) == 120.0);
  CHECK(link_bytes({.kind = LinkKind::windowed, .window = 101}) == 120.0);  // whatever the window
  CHECK(link_bytes({.kind = LinkKind::general, .window = 14}) == 120.0 + 4.0 * 14);  // the calendar's 4 B a step
  // a second coordinate: its held value and the receiver's own, 16 B more a link
  CHECK(link_bytes({.kind = LinkKind::windowed, .dimensions = 2, .window = 9}) == 136.0);
  CHECK(link_bytes({.kind = LinkKind::general, .dimensions = 2, .window = 14}) == 136.0 + 4.0 * 14);
  CHECK(link_bytes({.kind = LinkKind::graph, .dimensions = 2}) == 40.0);  // the CSR holds no values
}

TEST_CASE("link_bytes: a disk link is its arrays, the radio's pairs and candidates, and what RSS measured beyond") {
  // sender, receiver; D held values; held_sent, last_heard; in reach, carried, alive; the word
  const double exchange_2d = 4 + 4 + 8 * 2 + 8 + 8 + 3 + 8;
  const double radio = 12 + 1.44 * 16, meters = 2, rest = 20;
  const double words_2d = exchange_2d + radio + meters + rest;
  CHECK(link_bytes({.kind = LinkKind::disk, .dimensions = 2, .window = 3}) == Approx(words_2d));
  CHECK(words_2d == Approx(108.04));  // 104.7-107.7 B a link of peak RSS measured
  CHECK(link_bytes({.kind = LinkKind::disk, .dimensions = 1, .window = 3}) == Approx(words_2d - 8));
  // the full law keeps the receiver's own D values too
  CHECK(link_bytes({.kind = LinkKind::disk, .dimensions = 2, .window = 3, .keep_own = true}) == Approx(words_2d + 16));
  // jitter: H + 1 lists of 16 B messages, at 1.3x, the renumbering's 8 B and the measured 20 B
  for (double window : {6.0, 10.0, 12.0})
    CHECK(link_bytes({.kind = LinkKind::disk, .dimensions = 2, .window = window, .lists = true}) ==
          Approx(words_2d + 1.3 * 16 * window + 8 + 20));
  // without jitter a longer window costs nothing: the word is 8 B whatever H (< 64)
  CHECK(link_bytes({.kind = LinkKind::disk, .dimensions = 2, .window = 60}) == Approx(words_2d));
}

namespace {

// a 2-D disk of 1000 agents at delay 4 under a limit of 0.01 GiB
scene::Model disk(std::vector<std::string> more) {
  std::vector<std::string> sets = {"physics.enabled=false", "render.enabled=false", "output.states=false",
                                   "network.topology=disk",  "network.radio.range=1.0", "network.dimensions=2",
                                   "network.agents=1000",    "network.delay=4",        "memory_limit_gib=0.01"};
  sets.insert(sets.end(), more.begin(), more.end());
  return scene::load_default(sets);
}

// what memory_limit_gib leaves beside the history, over the bytes a link
std::int64_t links_allowed(const scene::Model& m, const scene::detail::LinkCost& cost) {
  const std::int32_t depth = m.consensus.def().network.history_depth(m.consensus.delay());
  const double history = scene::detail::memory_bytes({.agents = 1000, .dimensions = 2, .history_depth = depth});
  return static_cast<std::int64_t>((0.01 * 1073741824.0 - history) / link_bytes(cost));
}

}  // namespace

TEST_CASE("network.max_links: what memory_limit_gib leaves beside the history, at the disk's bytes a link") {
  const scene::Model plain = disk({}), full = disk({"network.model=full"}),
                     jittered = disk({"network.jitter=uniform", "network.jitter_max=3"});
  const std::int32_t depth = plain.consensus.def().network.history_depth(plain.consensus.delay());
  CHECK(plain.consensus.def().network.max_links ==
        links_allowed(plain, {.kind = LinkKind::disk, .dimensions = 2, .window = depth + 1.0}));
  CHECK(full.consensus.def().network.max_links ==
        links_allowed(full, {.kind = LinkKind::disk, .dimensions = 2, .window = depth + 1.0, .keep_own = true}));
  const std::int32_t jdepth = jittered.consensus.def().network.history_depth(jittered.consensus.delay());
  CHECK(jdepth == depth + 3);
  CHECK(jittered.consensus.def().network.max_links ==
        links_allowed(jittered, {.kind = LinkKind::disk, .dimensions = 2, .window = jdepth + 1.0, .lists = true}));
  // about 10^5 links at 108 B (the old 200 B allowed 5.4*10^4); fewer under the full law and with jitter
  CHECK(plain.consensus.def().network.max_links == Approx(0.01 * 1073741824.0 / 108.04).epsilon(0.03));
  CHECK(full.consensus.def().network.max_links < plain.consensus.def().network.max_links);
  CHECK(jittered.consensus.def().network.max_links < full.consensus.def().network.max_links);
}
