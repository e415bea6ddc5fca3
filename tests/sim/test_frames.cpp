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

TEST_CASE("frames ring a robot with goals at its goal, with its status from frame 0", "[sim][frames][robot]") {
  // robot 0 drives from (-1, -2) to (1, -2); robot 1 has no goal and follows the consensus
  const scene::Model m = scene::load_string(
      "steps = 40\n[network]\ntopology = \"path\"\nagents = 2\ndimensions = 2\ndelay = 2\n[render]\nenabled = true\nevery = 20\n"
      "[[robot]]\nstart = [-1.0, -2.0]\ngoal = [1.0, -2.0]\n",
      "goal.toml", {});
  std::int64_t frames = 0;
  sim::FrameSource source(m, "goal", [&](const render::FrameSnapshot& s) {
    ++frames;
    const render::RobotGlyph& r = s.robots[0];
    CHECK(r.target_x == 1.0);  // the goal, not the consensus state's point
    CHECK(r.target_y == -2.0);
    CHECK(r.ghost_x == r.target_x);  // no belief of a state it does not follow
    CHECK(r.ghost_y == r.target_y);
    if (s.step == 0) CHECK(s.robots_status.find("not at target: 0") != std::string::npos);
  });
  sim::StepObserver* o[] = {&source};
  sim::run(m, o);
  CHECK(frames == 3);
}
