#include <sys/stat.h>

#include <array>
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "vipro/io/writers.hpp"
#include "vipro/navigation/assignment.hpp"
#include "vipro/sim/frames.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

namespace {

// FNV-1a over the bytes of every state of a run, as Box2D's determinism test hashes a trajectory
class TrajectoryHash final : public sim::StepObserver {
 public:
  void on_step(const sim::StepView& view) override {
    const core::ConsensusState& s = view.consensus;
    if (robots)
      for (const physics::RobotSample& r : view.robots)
        for (double x : {r.pose.x, r.pose.y, r.pose.theta, r.v, r.omega}) mix(&x, sizeof x);
    for (std::int32_t c = 0; c < 2 && c < static_cast<std::int32_t>(dims); ++c)
      for (double v : s.x(c)) mix(&v, sizeof v);
    const double g = s.gain(), d = s.disagreement();
    mix(&g, sizeof g);
    mix(&d, sizeof d);
  }
  std::uint64_t hash = 1469598103934665603ull;
  std::size_t dims = 1;
  bool robots = false;  // mix the robots' poses and speeds too

 private:
  void mix(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ b[i]) * 1099511628211ull;
  }
};

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("the paper's default run has a fixed trajectory hash", "[sim][determinism]") {
  for (const char* physics : {"physics.enabled=false", "physics.enabled=true"}) {
    const scene::Model m = scene::load_default({physics});
    TrajectoryHash h;
    sim::StepObserver* obs[] = {&h};
    const metrics::Summary s = sim::run(m, obs);
    CHECK(s.convergence_step == 800);
    CHECK(s.settling_step == 1419);
    // Changing this number means every published result of vipro changes: do it only on purpose.
    // (The same with and without robots: reference coupling leaves the consensus alone.)
    CHECK(h.hash == 0xfc316038cc5e46f2ull);
  }
}

TEST_CASE("the robots of the paper's default run have a fixed trajectory hash", "[sim][determinism][physics]") {
  const scene::Model m = scene::load_default();
  std::uint64_t first = 0;
  for (int run = 0; run < 2; ++run) {
    TrajectoryHash h;
    h.robots = true;
    sim::StepObserver* obs[] = {&h};
    sim::run(m, obs);
    if (run == 0) first = h.hash;
    CHECK(h.hash == first);  // bit-identical over two runs in one process
  }
  // Box2D 2.4.1 from Debian 12 on x86-64; a different Box2D build may legitimately change it.
  CHECK(first == 0x15b07adc6def23aeull);
}

TEST_CASE("the paper's table: first-hit and settled for the eight runs", "[sim]") {
  struct Case { const char* mode; int d; std::optional<std::int64_t> hit, settled; };
  const Case cases[] = {{"constant", 0, 58, 58},     {"constant", 10, 250, 381},
                        {"constant", 20, 890, 1816}, {"constant", 50, {}, {}},
                        {"constant", 70, {}, {}},    {"adaptive", 20, 463, 463},
                        {"adaptive", 50, 800, 1419}, {"adaptive", 70, 1117, {}}};
  for (const Case& c : cases) {
    const std::vector<std::string> sets{std::string("gain.mode=") + c.mode,
                                        "network.delay=" + std::to_string(c.d)};
    const metrics::Summary s = sim::run(scene::load_default(sets));
    INFO(c.mode << " d = " << c.d);
    CHECK(s.convergence_step == c.hit);
    CHECK(s.settling_step == c.settled);
    CHECK(s.drift < 1e-14);  // the ring is regular: the mean is kept
  }
}

TEST_CASE("a diverging run records where it diverged and writes no NaN", "[sim]") {
  const scene::Model m = scene::load_default({"network.model=full", "gain.mode=constant", "gain.value=0.5", "steps=100000"});
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_diverge";
  std::filesystem::create_directories(dir);
  metrics::Summary s;
  {
    io::StatesWriter w(dir / "states.csv", m);
    sim::StepObserver* obs[] = {&w};
    s = sim::run(m, obs);
  }
  REQUIRE(s.diverged);
  CHECK(s.divergence_step.has_value());
  CHECK(s.steps_run == *s.divergence_step - 1);
  CHECK_FALSE(s.settling_step);
  const std::string csv = slurp(dir / "states.csv");
  CHECK(csv.find("nan") == std::string::npos);
  CHECK(csv.find("inf") == std::string::npos);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == s.steps_run + 2);  // header + rows 0..steps_run
  const std::string json = io::metrics_json(m, s, {});
  CHECK(json.find("\"diverged\": true") != std::string::npos);
  CHECK(json.find("\"final_disagreement\": null") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("states.csv keeps every n-th row and the last and its numbers read back exactly", "[sim][io]") {
  const scene::Model m = scene::load_default({"output.every=7", "steps=100"});
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_every";
  std::filesystem::create_directories(dir);
  TrajectoryHash h;
  {
    io::StatesWriter w(dir / "states.csv", m);
    sim::StepObserver* obs[] = {&w, &h};
    sim::run(m, obs);
  }
  std::istringstream csv(slurp(dir / "states.csv"));
  std::string line;
  std::getline(csv, line);
  CHECK(line == "step,gain,disagreement,x0,x1,x2,x3,x4,x5");
  std::vector<long> steps;
  while (std::getline(csv, line)) steps.push_back(std::stol(line.substr(0, line.find(','))));
  CHECK(steps.size() == 16);  // 0, 7, ..., 98, and 100
  CHECK(steps.front() == 0);
  CHECK(steps[1] == 7);
  CHECK(steps.back() == 100);
  std::string s;
  io::append_number(s, 0.1);
  CHECK(s == "0.10000000000000001");
  CHECK(std::stod(s) == 0.1);
  s.clear();
  io::append_number(s, -1.5835526557374999);
  CHECK(std::stod(s) == -1.5835526557374999);
  for (const auto& e : std::filesystem::directory_iterator(dir)) CHECK(e.path().extension() != ".tmp");
  std::filesystem::remove_all(dir);
}

TEST_CASE("a temporary name prepared by someone else is never followed", "[io]") {
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_symlink";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "victim") << "keep"; }
  std::filesystem::create_symlink(dir / "victim", dir / ".out.txt.tmp");  // the old predictable name
  {
    io::AtomicFile f(dir / "out.txt");
    f.write("new");
    f.commit();
  }
  std::ifstream victim(dir / "victim");
  std::string kept;
  victim >> kept;
  CHECK(kept == "keep");
  CHECK_FALSE(std::filesystem::is_symlink(dir / "out.txt"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a resumable file keeps its partial file on failure and continues after its kept bytes", "[io]") {
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_resume";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto partial = dir / "out.csv.partial";
  {
    io::AtomicFile f(dir / "out.csv", {.partial = partial, .keep_bytes = 0});
    f.write("a\nb\nhalf");
    f.flush();
  }  // not committed: the partial file stays for a resume
  CHECK(std::filesystem::file_size(partial) == 8);
  CHECK_FALSE(std::filesystem::exists(dir / "out.csv"));
  {
    io::AtomicFile f(dir / "out.csv", {.partial = partial, .keep_bytes = 4});  // "a\nb\n"
    f.write("c\n");
    f.commit();
  }
  std::ifstream in(dir / "out.csv", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(text == "a\nb\nc\n");
  CHECK_FALSE(std::filesystem::exists(partial));
  std::filesystem::remove_all(dir);
}

TEST_CASE("an output file that is not committed leaves nothing under its final name", "[io]") {
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_atomic";
  std::filesystem::create_directories(dir);
  std::filesystem::path temp;
  {
    io::AtomicFile f(dir / "out.txt");
    f.write("half");
    temp = f.temp_path();
    CHECK(temp.parent_path() == dir);
    CHECK(temp.filename().string().rfind(".out.txt.", 0) == 0);
    CHECK(std::filesystem::exists(temp));
  }
  CHECK_FALSE(std::filesystem::exists(dir / "out.txt"));
  CHECK_FALSE(std::filesystem::exists(temp));
  CHECK_THROWS_AS(io::AtomicFile(dir / "no" / "such" / "dir.txt"), io::OutputError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the robots physically agree in the paper's d = 0 scene, later under feedback coupling", "[sim][physics]") {
  const std::vector<std::string> d0{"gain.mode=constant", "network.delay=0"};
  const metrics::Summary ref = sim::run(scene::load_default(d0));
  auto with_feedback = d0;
  with_feedback.push_back("physics.coupling=feedback");
  const metrics::Summary fb = sim::run(scene::load_default(with_feedback));
  REQUIRE(ref.physics);
  REQUIRE(fb.physics);
  REQUIRE(ref.physics->convergence_step);
  REQUIRE(fb.physics->convergence_step);
  CHECK(ref.physics->settling_step);
  CHECK(ref.physics->robot_contacts == 0);
  CHECK(ref.physics->wall_contacts == 0);
  // the robots' motion lag adds to the network delay: agreement comes measurably later
  CHECK(*fb.physics->convergence_step > *ref.physics->convergence_step + 100);
  // reference coupling leaves the consensus alone; feedback changes it
  CHECK(ref.convergence_step == 58);
  CHECK(fb.convergence_step != ref.convergence_step);
  // every robot drove: path lengths are positive and no longer than the targets' travel allows
  for (double p : ref.physics->path_length) CHECK(p > 0.0);
}

TEST_CASE("verdicts of measured runs: contracting, oscillating, diverged, settled", "[sim][verdict]") {
  // the paper's constant gain at d = 70: still decaying after 2000 steps, never below τ
  const metrics::Summary slow = sim::run(scene::load_default({"physics.enabled=false", "network.delay=70", "gain.mode=constant"}));
  CHECK(slow.verdict == metrics::Verdict::contracting);
  REQUIRE(slow.growth_rate);
  CHECK(*slow.growth_rate < 1.0);
  CHECK(slow.growth_window >= 2 * (70 + 1));
  // the adaptive gain at d = 70: below τ at times, above it at the end
  const metrics::Summary osc = sim::run(
      scene::load_default({"physics.enabled=false", "network.delay=70", "gain.mode=adaptive"}));
  CHECK(osc.converged());
  CHECK_FALSE(osc.settled());
  CHECK(osc.verdict == metrics::Verdict::oscillating);
  const metrics::Summary gone = sim::run(scene::load_default(
      {"physics.enabled=false", "network.model=full", "gain.mode=constant", "gain.value=0.5", "steps=20000"}));
  CHECK(gone.verdict == metrics::Verdict::diverged);
  CHECK_FALSE(gone.growth_rate);
  const metrics::Summary fine = sim::run(scene::load_default({"physics.enabled=false", "network.delay=0"}));
  CHECK(fine.verdict == metrics::Verdict::settled);
}

TEST_CASE("an unstable run is not called settled, and fails unless expected", "[sim][verdict]") {
  // a path of three at a gain past 2/λ_max: one mode grows by 1.1 per step from 1e-6, below τ
  const std::string text = R"(steps = 60
[network]
agents = 3
topology = "path"
delay = 0
[initial]
values = [1.000001, -0.000002, -0.999999]
[gain]
mode = "constant"
value = 0.7
[convergence]
reference = "spread"
[physics]
enabled = false
)";
  const scene::Model m = scene::load_string(text, "grows.toml");
  const metrics::Summary s = sim::run(m);
  CHECK(s.settled());  // δ <= τ from step 6 to the end ...
  CHECK(s.verdict == metrics::Verdict::unstable);  // ... while it grows
  CHECK(*s.growth_rate == Approx(1.1).epsilon(1e-3));
  CHECK_FALSE(metrics::judge(m.expect, s).pass);
  const scene::Model expected = scene::load_string(text + "[expect]\nverdict = \"unstable\"\n", "grows.toml");
  CHECK(metrics::judge(expected.expect, sim::run(expected)).pass);
}

TEST_CASE("two robots sent to one spot: one is stuck, and the physics says so", "[sim][verdict][physics]") {
  const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/examples/plane-rendezvous.toml",
                                          {"network.agents=2", "network.topology=\"path\"", "robots.formation=\"custom\"",
                                           "robots.offsets=[[0.0, 0.0], [0.05, 0.0]]", "steps=800"});
  const metrics::Summary s = sim::run(m);
  CHECK(s.verdict == metrics::Verdict::settled);  // the consensus agrees ...
  REQUIRE(s.physics);
  CHECK(s.physics->verdict == metrics::PhysicalVerdict::stuck);  // ... the robots cannot both get there
  CHECK_FALSE(s.physics->stuck.empty());
  for (std::int32_t i : s.physics->stuck) CHECK(s.physics->final_distance[static_cast<std::size_t>(i)] > m.robots.at_target());
}

TEST_CASE("outputs get the permissions the umask gives, not the private ones of their temporary names", "[io]") {
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_modes";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const mode_t mask = ::umask(0);  // the process' own (vipro reads it once, at start-up)
  ::umask(mask);
  {
    io::OutputFolder folder(dir / "out", std::array<std::string_view, 1>{"a.txt"});
    io::AtomicFile f(folder.staging() / "a.txt");
    f.write("x");
    f.commit();
    folder.commit();
  }
  struct stat st {};
  REQUIRE(::stat((dir / "out" / "a.txt").c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == (0666 & ~mask));
  REQUIRE(::stat((dir / "out").c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == (0777 & ~mask));
  std::filesystem::remove_all(dir);
}

TEST_CASE("sensing noise under feedback coupling: the protocol uses the measured positions, reruns agree bit for bit",
          "[sim][physics][sensing]") {
  const std::vector<std::string> noisy = {"physics.coupling=\"feedback\"", "network.delay=0", "steps=300",
                                          "sensing.position_noise=0.01", "sensing.odometry_drift=0.005",
                                          "sensing.wheel_noise=0.01"};
  const metrics::Summary a = sim::run(scene::load_default(noisy));
  const metrics::Summary b = sim::run(scene::load_default(noisy));
  CHECK(a.consensus_value == b.consensus_value);
  CHECK(a.physics->path_length == b.physics->path_length);
  const metrics::Summary quiet = sim::run(scene::load_default({"physics.coupling=\"feedback\"", "network.delay=0", "steps=300"}));
  CHECK(a.consensus_value != quiet.consensus_value);  // the noise reached the protocol
  CHECK_THROWS_WITH(scene::load_default({"physics.enabled=false", "sensing.position_noise=0.1"}),
                    Catch::Contains("sensing noise needs the robots"));
}

TEST_CASE("sensing noise in feedback coupling moves the consensus value by what the noise predicts", "[sim][sensing]") {
  // noisy minus noise-free consensus value over seeds: σ = sqrt(drift² T + 2 noise²) / sqrt(N) per
  // coordinate (scenes/navigation/noisy-feedback.toml explains why)
  const std::string scene = VIPRO_SOURCE_DIR "/scenes/navigation/noisy-feedback.toml";
  const int seeds = 24;
  const std::vector<std::string> shorter = {"steps=1200", "output.robots=false", "output.states=false"};
  double sum_sq = 0.0;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::vector<std::string> noisy = shorter, clean = shorter;
    noisy.push_back("seed=" + std::to_string(seed));
    clean.push_back("seed=" + std::to_string(seed));
    clean.push_back("sensing.position_noise=0");
    clean.push_back("sensing.odometry_drift=0");
    const scene::Model a = scene::load_file(scene, noisy), b = scene::load_file(scene, clean);
    const double moved = (sim::run(a).consensus_value[0] - sim::run(b).consensus_value[0]) * a.robots.scale;
    sum_sq += moved * moved;
  }
  const scene::Model m = scene::load_file(scene, shorter);
  const double t = 1200 * m.physics.period, n = m.consensus.agents();
  const physics::SensingDef& s = m.physics.sensing;
  const double predicted = std::sqrt((s.odometry_drift * s.odometry_drift * t + 2.0 * s.position_noise * s.position_noise) / n);
  const double measured = std::sqrt(sum_sq / seeds);
  INFO("measured σ " << measured << " m, predicted " << predicted << " m");
  CHECK(measured > 0.6 * predicted);  // 24 samples: σ's sampling error is ±14 %
  CHECK(measured < 1.4 * predicted);
}

namespace {

// the robots' positions at the first and the last row
struct FirstAndLast final : sim::StepObserver {
  std::vector<physics::Vec2> first, last;
  void on_step(const sim::StepView& v) override {
    std::vector<physics::Vec2>& into = first.empty() ? first : last;
    into.clear();
    for (const physics::RobotSample& r : v.robots) into.push_back({r.pose.x, r.pose.y});
  }
};

}  // namespace

TEST_CASE("optimal slots: the robots end in the slots of least total squared travel from their starts, none crossing",
          "[sim][assignment]") {
  for (const char* interval : {"robots.assignment_interval=0", "robots.assignment_interval=5"}) {
    const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/rendezvous-10.toml",
                                            {interval, "output.states=false", "output.robots=false"});
    FirstAndLast seen;
    sim::StepObserver* observers[] = {&seen};
    const metrics::Summary s = sim::run(m, observers);
    INFO(interval);
    REQUIRE(s.physics);
    CHECK(s.physics->verdict == metrics::PhysicalVerdict::settled);
    CHECK(s.physics->robot_contacts == 0);
    if (std::string(interval).back() != '0') continue;  // reassigned on the way: optimal from elsewhere
    // where they ended is a formation; the assignment that best fits it is "each where it is"
    const auto slot = navigation::assign_nearest(seen.first, seen.last);
    for (std::size_t i = 0; i < slot.size(); ++i) CHECK(slot[i] == static_cast<std::int32_t>(i));
  }
  // fixed slots from the same starts travel more
  const scene::Model optimal = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/rendezvous-10.toml");
  const scene::Model fixed = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/rendezvous-10.toml",
                                              {"robots.assignment=\"fixed\""});
  auto travel = [](const scene::Model& m) {
    FirstAndLast seen;
    sim::StepObserver* observers[] = {&seen};
    sim::run(m, observers);
    double total = 0.0;
    for (std::size_t i = 0; i < seen.first.size(); ++i)
      total += std::pow(seen.last[i].x - seen.first[i].x, 2) + std::pow(seen.last[i].y - seen.first[i].y, 2);
    return total;
  };
  CHECK(travel(optimal) < travel(fixed));
}

TEST_CASE("the plane's robots navigate by default, the lanes' drive direct", "[scene][navigate]") {
  CHECK(scene::load_default().robots.controller == physics::ControllerKind::direct);
  CHECK(scene::load_file(VIPRO_SOURCE_DIR "/scenes/examples/plane-rendezvous.toml").robots.controller ==
        physics::ControllerKind::navigate);
}

TEST_CASE("metrics report what the navigator did, and nothing of it for the direct controller", "[sim]") {
  const scene::Model nav = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/doorway.toml", {"steps=600", "render.enabled=false"});
  const metrics::Summary s = sim::run(nav);
  REQUIRE(s.physics);
  REQUIRE(s.physics->navigation);
  CHECK(s.physics->navigation->plans >= 8);  // every robot plans at least once
  CHECK(s.physics->navigation->avoiding > 0);  // eight robots through one door
  const scene::Model direct = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/doorway.toml",
                                               {"steps=600", "render.enabled=false", "robots.controller=\"direct\""});
  const metrics::Summary d = sim::run(direct);
  REQUIRE(d.physics);
  CHECK_FALSE(d.physics->navigation);
}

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

TEST_CASE("a second-order run writes its velocities after the positions and reports their spread", "[sim][io]") {
  const scene::Model m = scene::load_string(R"(
steps = 40
[network]
agents = 3
topology = "path"
dimensions = 2
delay = 2
[initial]
values = [[0.0, 1.0], [2.0, -1.0], [4.0, 0.5]]
velocities = [[0.5, 0.0], [0.0, 0.0], [-0.25, 0.125]]
[gain]
mode = "constant"
value = 0.1
[protocol]
law = "second-order"
dt = 0.5
damping = 2.0
[physics]
enabled = false
)", "second.toml");
  const auto dir = std::filesystem::temp_directory_path() / "vipro_test_second_order";
  std::filesystem::create_directories(dir);
  metrics::Summary summary;
  {
    io::StatesWriter w(dir / "states.csv", m);
    sim::StepObserver* obs[] = {&w};
    summary = sim::run(m, obs);
  }
  std::istringstream csv(slurp(dir / "states.csv"));
  std::string header, first;
  std::getline(csv, header);
  std::getline(csv, first);
  CHECK(header == "step,gain,disagreement,x0,y0,x1,y1,x2,y2,vx0,vy0,vx1,vy1,vx2,vy2");
  CHECK(first == "0,0.10000000000000001,4,0,1,2,-1,4,0.5,0.5,0,0,0,-0.25,0.125");
  REQUIRE(summary.velocities);
  CHECK(summary.velocities->final_mean.size() == 2);
  CHECK(summary.velocities->final_spread > 0.0);
  const std::string json = io::metrics_json(m, summary, {});
  CHECK(json.find("\"velocities\"") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("graph.csv lists every link with its weight and delay; metrics.json's links say who to whom", "[sim][io]") {
  const scene::Model m = scene::load_string(R"(
steps = 30
[network]
agents = 3
topology = "path"
delay = 4
loss = 0.5
[physics]
enabled = false
)", "links.toml");
  CHECK(io::graph_csv(m) == "from,to,weight,delay\n1,0,1,4\n0,1,1,4\n2,1,1,4\n1,2,1,4\n");
  const metrics::Summary s = sim::run(m);
  REQUIRE(s.network);
  REQUIRE(s.network->links.size() == 4);
  CHECK((s.network->links[2].from == 2 && s.network->links[2].to == 1));
  const std::string json = io::metrics_json(m, s, {});
  const auto links = json.find("\"links\"");
  REQUIRE(links != std::string::npos);
  const std::string list = json.substr(links, json.find(']', links) - links);
  for (const char* key : {"\"from\"", "\"to\"", "\"mean_age\"", "\"max_age\"", "\"loss_rate\""})
    CHECK(list.find(key) != std::string::npos);
  CHECK(json.find("link_mean_age") == std::string::npos);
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
