// Every output described once (vipro/io/schema.hpp): docs/outputs-reference.md is the tables'
// Markdown, every key a scene's metrics.json holds is a row of its table and every row is held by
// some scene, and the headers read off the tables are the ones vipro wrote before they existed.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "sweep/record.hpp"
#include "sweep/summary.hpp"
#include "vipro/io/schema.hpp"

using namespace vipro;
namespace fs = std::filesystem;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<io::OutputDoc> every_output() {
  std::vector<io::OutputDoc> all = io::run_outputs();
  all.push_back(app::sweep::csv_doc());
  all.push_back(app::sweep::summary_doc());
  return all;
}

// the key paths of a metrics.json, as the table names them (physics.tracking_rms, network.links[].from)
void key_paths(const nlohmann::json& j, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& [key, value] : j.items()) {
    const std::string path = prefix + key;
    out.insert(path);
    if (value.is_object()) key_paths(value, path + ".", out);
    if (value.is_array())
      for (const auto& e : value)
        if (e.is_object()) key_paths(e, path + "[].", out);
  }
}

}  // namespace

TEST_CASE("docs/outputs-reference.md is the outputs' tables field by field", "[io][docs]") {
  const fs::path file = fs::path(VIPRO_SOURCE_DIR) / "docs/outputs-reference.md";
  const std::vector<io::OutputDoc> outputs = every_output();
  const std::string expected = io::reference_markdown(outputs);
  if (std::getenv("VIPRO_UPDATE_DOCS")) std::ofstream(file, std::ios::binary) << expected;
  const std::string actual = read_all(file);
  std::istringstream a(actual), e(expected);
  std::string la, le;
  for (int line = 1; std::getline(e, le); ++line) {
    const bool more = static_cast<bool>(std::getline(a, la));
    INFO("docs/outputs-reference.md line " << line
                                           << " differs from the tables in code; regenerate it with "
                                              "VIPRO_UPDATE_DOCS=1 build/release/tests/test_io \"[docs]\"");
    REQUIRE(more);
    REQUIRE(la == le);
  }
  INFO("docs/outputs-reference.md has lines after the tables' end");
  CHECK(!std::getline(a, la));
  std::size_t fields = 0;
  for (const io::OutputDoc& o : outputs) fields += o.fields.size();
  CHECK(fields > 150);  // every output is there, not an empty list
}

TEST_CASE("every key a scene's metrics.json holds is in the table and every row is held by one", "[io][docs]") {
  const io::OutputDoc& doc = io::run_output("metrics.json");
  std::set<std::string> rows, held;
  for (const io::FieldDoc& f : doc.fields) rows.insert(std::string(f.name));
  const fs::path golden = fs::path(VIPRO_SOURCE_DIR) / "tests/regression/metrics";
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(golden)) {
    if (!e.is_regular_file() || e.path().extension() != ".json") continue;
    ++files;
    std::set<std::string> keys;
    key_paths(nlohmann::json::parse(read_all(e.path())), "", keys);
    for (const std::string& k : keys) {
      INFO(e.path().string() << " holds '" << k << "', which metrics.json's table (src/io/metrics_json.cpp) lacks");
      CHECK(rows.count(k) == 1);
    }
    held.insert(keys.begin(), keys.end());
  }
  REQUIRE(files > 20);
  // rows no scene of the repository writes: a run stopped part-way (Python's Simulation.metrics);
  // a run split over MPI ranks (tests/distributed compares those with the single process); a
  // setting no scene uses (geometric jitter: tests/sim/test_metrics_settings.cpp)
  const std::set<std::string> not_in_a_scene = {"ended", "distributed", "distributed.ranks", "distributed.batch",
                                                "distributed.exchanges", "distributed.messages_per_exchange",
                                                "distributed.bytes_per_exchange", "distributed.partition",
                                                "distributed.bandwidth", "distributed.halo_agents", "network.jitter_p"};
  for (const std::string& r : rows) {
    INFO("metrics.json's table has '" << r << "', which no scene's golden metrics.json holds");
    CHECK((held.count(r) == 1 || not_in_a_scene.count(r) == 1));
  }
}

TEST_CASE("the headers read off the tables are the files' headers", "[io][docs]") {
  using namespace std::string_view_literals;
  const io::OutputDoc& states = io::run_output("states.csv");
  const std::string_view one_d[] = {io::when::one_d}, two_d[] = {io::when::two_d};
  const std::string_view second_1d[] = {io::when::one_d, io::when::second_order_1d};
  const std::string_view second_2d[] = {io::when::two_d, io::when::second_order_2d};
  CHECK(io::csv_header(states, one_d, 3) == "step,gain,disagreement,x0,x1,x2\n");
  CHECK(io::csv_header(states, two_d, 2) == "step,gain,disagreement,x0,y0,x1,y1\n");
  CHECK(io::csv_header(states, second_1d, 2) == "step,gain,disagreement,x0,x1,v0,v1\n");
  CHECK(io::csv_header(states, second_2d, 2) == "step,gain,disagreement,x0,y0,x1,y1,vx0,vy0,vx1,vy1\n");
  CHECK(io::csv_header(io::run_output("robots.csv")) ==
        "time,step,robot,x,y,theta,v,omega,target_x,target_y,measured_x,measured_y,measured_theta\n");
  CHECK(io::csv_header(io::run_output("network.csv")) == "step,links,components,lambda2\n");
  CHECK(io::csv_header(io::run_output("graph.csv")) == "from,to,weight,delay\n");
  const std::string_view radio[] = {io::when::radio};
  CHECK(io::csv_header(io::run_output("messages.csv")) == "send_step,receive_step,from,to,value,age,dropped,used\n");
  CHECK(io::csv_header(io::run_output("messages.csv"), radio) ==
        "send_step,receive_step,from,to,value,age,dropped,used,from_x,from_y,to_x,to_y\n");
  // the sweep's: the CLI tests' sweep, written before the tables were
  const std::string sweep = read_all(fs::path(VIPRO_SOURCE_DIR) / "tests/cli/good/sweep.csv");
  CHECK(app::sweep::header({"network.delay", "gain.mode", "seed"}, false) == sweep.substr(0, sweep.find('\n') + 1));
  CHECK(app::sweep::header({"seed"}, true, 2) ==
        "run,seed,converged,convergence_step,settled,settling_step,final_disagreement,consensus_value_x,"
        "consensus_value_y,drift,diverged,divergence_step,threshold,verdict,error,growth_rate,physical_convergence_step,"
        "physical_settling_step,tracking_rms,tracking_max,collisions,path_length,robot_settling_time,robot_contacts,"
        "wall_contacts,min_clearance,physical_verdict,expected,expected_if_settled\n");
}

TEST_CASE("an axis label carries the column's unit", "[io][docs]") {
  const io::OutputDoc sweep = app::sweep::csv_doc();
  CHECK(io::axis_label(*io::find_field(sweep, "convergence_step")) == "convergence_step (step)");
  CHECK(io::axis_label(*io::find_field(sweep, "tracking_rms")) == "tracking_rms (m)");
  CHECK(io::axis_label(*io::find_field(sweep, "converged")) == "converged");
  CHECK(io::find_field(sweep, "no_such_column") == nullptr);
  CHECK(std::string(io::find_field(sweep, "drift")->meaning).find("largest") != std::string::npos);  // a max, said so
}
