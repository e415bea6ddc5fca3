// What the frames show: who broadcast in an event-triggered run, and the values lost on their link.
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>

#include "vipro/sim/frames.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

TEST_CASE("frames of an event-triggered run mark who broadcast, and draw no values in flight", "[sim][frames]") {
  const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/protocols/event-d20.toml", {"steps=800"});
  std::int64_t frames = 0, rings = 0, quiet_frames = 0;
  sim::FrameSource source(m, "event", [&](const render::FrameSnapshot& s) {
    ++frames;
    CHECK(s.event_triggered);
    CHECK(s.messages.empty());
    std::int64_t here = 0;
    for (const render::RobotGlyph& r : s.robots) here += r.broadcast;
    if (s.step == 0) CHECK(here == 6);  // everyone broadcasts x(0)
    rings += here;
    quiet_frames += here == 0;
  });
  sim::StepObserver* o[] = {&source};
  const metrics::Summary s = sim::run(m, o);
  REQUIRE(s.trigger);
  CHECK(frames > 100);
  CHECK(rings < 6 * frames);  // not every robot at every frame ...
  CHECK(quiet_frames > 0);    // ... and frames where nobody did
}

TEST_CASE("frames mark the values lost on their link and only those", "[sim][frames]") {
  auto lost_and_flying = [](const std::string& loss) {
    const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/examples/lossy-links.toml",
                                            {"steps=200", "network.loss=" + loss, "physics.enabled=true",
                                             "render.enabled=true", "render.every=10"});
    std::int64_t lost = 0, flying = 0;
    bool legend = false;
    sim::FrameSource source(m, "lossy", [&](const render::FrameSnapshot& s) {
      lost += static_cast<std::int64_t>(s.lost.size());
      flying += static_cast<std::int64_t>(s.messages.size());
      legend = s.lossy;
    });
    sim::StepObserver* o[] = {&source};
    sim::run(m, o);
    return std::tuple{lost, flying, legend};
  };
  const auto [none_lost, none_flying, none_legend] = lost_and_flying("0.0");
  CHECK(none_lost == 0);
  CHECK(none_flying > 0);
  CHECK_FALSE(none_legend);
  const auto [all_lost, all_flying, all_legend] = lost_and_flying("1.0");
  CHECK(all_flying == 0);  // every value is lost: nothing is drawn as arriving
  CHECK(all_lost == none_flying);  // the same values, each a cross instead of a dot
  CHECK(all_legend);
  const auto [some_lost, some_flying, some_legend] = lost_and_flying("0.4");
  CHECK(some_lost + some_flying == none_flying);
  CHECK(some_lost > none_flying / 4);
  CHECK(some_lost < none_flying / 2);
}
