// vipro sweep's units: the plan, the resume and the summary (src/app/sweep/).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "csv_file.hpp"
#include "sweep/fingerprint.hpp"
#include "sweep/plan.hpp"
#include "sweep/record.hpp"
#include "sweep/resume.hpp"
#include "sweep/summary.hpp"
#include "vipro/scene/error.hpp"

using namespace vipro::app::sweep;

namespace {

// a run's record as a sweep makes it, from a summary with the given steps
Record record(const Plan& plan, std::int64_t run, std::optional<std::int64_t> hit, std::optional<std::int64_t> set) {
  vipro::metrics::Summary s;
  s.convergence_step = hit;
  s.settling_step = set;
  s.consensus_value = {0.5};
  vipro::metrics::ExpectDef e;
  e.converged = true;
  return from_run(run, plan.assignment(run), s, e, false);
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

}  // namespace

TEST_CASE("plan: lists, ranges and counts, the last key varies fastest", "[sweep]") {
  const Plan p = make_plan({"network.delay=0,10,20", "seed=5:7"});
  CHECK(p.runs == 9);
  CHECK(p.assignment(0) == std::vector<std::string>{"0", "5"});
  CHECK(p.assignment(1) == std::vector<std::string>{"0", "6"});
  CHECK(p.assignment(3) == std::vector<std::string>{"10", "5"});
  CHECK(p.assignment(8) == std::vector<std::string>{"20", "7"});
  CHECK(p.key_index("seed") == 1);
  CHECK(p.key_index("gain.value") == -1);
  CHECK(expand_values("0.1:0.2:3", "w", 0) == std::vector<std::string>{"0.10000000000000001", "0.15000000000000002", "0.20000000000000001"});
  CHECK(expand_values("0.1:0.2:n=3", "w", 0) == expand_values("0.1:0.2:3", "w", 0));
  // a step: whole numbers stay whole, HI is included when on the grid, each value is LO + i S
  CHECK(expand_values("0:80:step=10", "w", 0) == std::vector<std::string>{"0", "10", "20", "30", "40", "50", "60", "70", "80"});
  CHECK(expand_values("0:25:step=10", "w", 0) == std::vector<std::string>{"0", "10", "20"});
  CHECK(expand_values("0:0.3:step=0.1", "w", 0) ==
        std::vector<std::string>{"0", "0.10000000000000001", "0.20000000000000001", "0.30000000000000004"});
  CHECK_THROWS_WITH(expand_values("0:8:step=0", "w", 0), Catch::Contains("a step S > 0"));
  CHECK_THROWS_WITH(expand_values("0:8:step=x", "w", 0), Catch::Contains("LO:HI:step=S"));
  // a range that reads but does not make values says which part to change
  CHECK_THROWS_WITH(expand_values("8:0", "w", 0), Catch::Contains("LO is above HI"));
  CHECK_THROWS_WITH(expand_values("1:0:n=3", "w", 0), Catch::Contains("LO is above HI"));
  CHECK_THROWS_WITH(expand_values("0:nan", "w", 0), Catch::Contains("finite numbers"));
  CHECK_THROWS_WITH(expand_values("nan:1:n=3", "w", 0), Catch::Contains("finite numbers"));
  CHECK_THROWS_WITH(expand_values("0:inf:3", "w", 0), Catch::Contains("finite numbers"));
  CHECK_THROWS_WITH(expand_values("0:8:n=0", "w", 0), Catch::Contains("a count N from 1 to 10^7"));
  CHECK_THROWS_WITH(expand_values("0.5:2", "w", 0), Catch::Contains("whole ends"));
  CHECK_THROWS_WITH(expand_values("0:10000000", "w", 0), Catch::Contains("at most 10^7 values"));
  CHECK(value_list("0:9999999", "w", 0).size() == 10'000'000);
}

TEST_CASE("plan: lists are made on demand, and the run count is checked from their lengths", "[sweep]") {
  const Plan p = make_plan({"seed=0:9999999", "gain.value=0.5:1.5:step=0.25"});
  CHECK(p.runs == 50'000'000);
  CHECK(p.values[0].is_range());
  CHECK(p.values[0].size() == 10'000'000);
  CHECK(p.assignment(p.runs - 1) == std::vector<std::string>{"9999999", "1.5"});
  CHECK(p.assignment(7) == std::vector<std::string>{"1", "1"});
  CHECK_FALSE(make_plan({"seed=3,1,3"}).values[0].is_range());
  // 10^14 runs: refused from the lengths, before 2 x 10^7 values would be made (a 2 GB plan before)
  CHECK_THROWS_WITH(make_plan({"seed=0:9999999", "network.delay=0:9999999"}), Catch::Contains("more than 10^8 runs"));
}

TEST_CASE("plan: bad lists are refused at their position", "[sweep]") {
  CHECK_THROWS_AS(make_plan({"seed"}), vipro::InputError);
  CHECK_THROWS_AS(make_plan({"seed=1,,2"}), vipro::InputError);
  CHECK_THROWS_AS(make_plan({"seed=1:2", "seed=3"}), vipro::InputError);
  CHECK_THROWS_AS(make_plan({"seed=5:1"}), vipro::InputError);
  try {
    make_plan({"a=1", "b=1,,2"});
    FAIL("no error");
  } catch (const vipro::InputError& e) {
    CHECK(std::string(e.what()).find("--vary[2]") != std::string::npos);
  }
}

TEST_CASE("resume: complete rows of this plan are kept, a cut row, a wrong value or a wrong header is not", "[sweep]") {
  const Plan plan = make_plan({"network.delay=0,10", "seed=1:3"});
  const std::string head = header(plan.keys, false);
  std::string rows;
  for (std::int64_t r = 0; r < 4; ++r) rows += record(plan, r, r == 2 ? std::nullopt : std::optional<std::int64_t>{100 + r}, 200 + r).row;

  SECTION("every complete row") {
    const Kept k = read_partial(write_file("vipro_resume_a.csv", head + rows), head, plan);
    REQUIRE(k.header_matches);
    REQUIRE(k.records.size() == 4);
    CHECK(k.bytes == head.size() + rows.size());
    CHECK(k.records[1].first_hit == 101);
    CHECK_FALSE(k.records[2].first_hit);
    CHECK(k.records[3].settled == 203);
    CHECK(k.records[0].expected);
    CHECK_FALSE(k.records[2].expected);  // converged = true expected, none found
  }
  SECTION("a row cut by the kill is dropped") {
    const std::string cut = head + rows + rows.substr(0, 10);
    const Kept k = read_partial(write_file("vipro_resume_b.csv", cut), head, plan);
    CHECK(k.records.size() == 4);
    CHECK(k.bytes == head.size() + rows.size());
  }
  SECTION("rows of another sweep (other values) end what is kept") {
    const Plan other = make_plan({"network.delay=0,20", "seed=1:3"});
    std::string mixed = record(plan, 0, 1, 1).row + record(other, 1, 1, 1).row;  // run 1: (0, 2) in both
    mixed += record(other, 3, 1, 1).row;                                         // run 3: (20, 1) vs (10, 1)
    const Kept k = read_partial(write_file("vipro_resume_c.csv", head + mixed), head, plan);
    CHECK(k.records.size() == 2);
  }
  SECTION("another header refuses the resume") {
    const Kept k = read_partial(write_file("vipro_resume_d.csv", header({"seed"}, false) + rows), head, plan);
    CHECK_FALSE(k.header_matches);
  }
}

TEST_CASE("summary: one row per non-seed group, from the records, with quantiles of the steps", "[sweep]") {
  const Plan plan = make_plan({"network.delay=0,10", "seed=1:5"});
  std::vector<Record> records;
  for (std::int64_t r = 0; r < plan.runs; ++r)
    records.push_back(record(plan, r, r < 5 ? std::optional<std::int64_t>{10 * (r + 1)} : std::nullopt, r < 5 ? std::optional<std::int64_t>{100} : std::nullopt));
  records[9].failed = true;  // one unstable run of delay 10
  const std::string s = summary_csv(plan, records);
  CHECK(s == "network.delay,runs,refused,converged,settled,first_hit_p10,first_hit_median,first_hit_p90,settled_p10,"
             "settled_median,settled_p90,unstable,expected,expected_if_settled\n"
             "0,5,0,1,1,14,30,46,100,100,100,0,1,1\n"
             "10,5,0,0,0,,,,,,,0.2,0,0\n");
  CHECK(quantile({3, 1, 2}, 0.5) == 2);
  CHECK(quantile({1, 2}, 0.25) == 1.25);
  CHECK(std::isnan(quantile({}, 0.5)));
}

TEST_CASE("a record's expectations count an unexpected divergence as a failure", "[sweep]") {
  const Plan plan = make_plan({"seed=1"});
  vipro::metrics::Summary s;
  s.diverged = true;
  s.divergence_step = 40;
  s.verdict = vipro::metrics::Verdict::diverged;
  const Record r = from_run(0, plan.assignment(0), s, {}, false);
  CHECK_FALSE(r.expected);
  CHECK(r.failed);
  CHECK(r.row.find(",diverged,") != std::string::npos);
  vipro::metrics::ExpectDef expects_it;
  expects_it.diverged = true;
  CHECK(from_run(0, plan.assignment(0), s, expects_it, false).expected);
}

TEST_CASE("fingerprint: the same sweep matches, another scene text, --set, --vary or physics says what differs", "[sweep]") {
  using vipro::app::sweep::Fingerprint;
  const Fingerprint a = Fingerprint::of("s.toml", "steps = 10\n", {"gain.min=0.03"}, {"seed=0:9"}, false);
  CHECK(a.difference(a).empty());
  CHECK(a.difference(Fingerprint::of("s.toml", "steps = 11\n", {"gain.min=0.03"}, {"seed=0:9"}, false)).find("scene s.toml") !=
        std::string::npos);
  CHECK(Fingerprint::of("s.toml", "steps = 10\n", {}, {"seed=0:9"}, false).difference(a) == "'set gain.min=0.03' is not there now");
  CHECK(Fingerprint::of("s.toml", "steps = 10\n", {"gain.min=0.03"}, {"seed=0:19"}, false).difference(a) ==
        "'vary seed=0:19' now, 'vary seed=0:9' before");
  CHECK(Fingerprint::of("s.toml", "steps = 10\n", {"gain.min=0.03"}, {"seed=0:9"}, true).difference(a) ==
        "'physics on' now, 'physics off' before");
  CHECK(Fingerprint::of("s.toml", "", {"a=1", "b=2"}, {}, false)
            .difference(Fingerprint::of("s.toml", "", {"b=2", "a=1"}, {}, false)) == "the order of --set or --vary");
  const auto file = std::filesystem::temp_directory_path() / "vipro_fingerprint.txt";
  std::ofstream(file, std::ios::binary) << a.text();
  const auto back = Fingerprint::read(file);
  REQUIRE(back);
  CHECK(back->difference(a).empty());
  CHECK_FALSE(Fingerprint::read(file.string() + ".none"));
}

TEST_CASE("a run of a scene that expects nothing has no expected value, a 2-D run one value per coordinate", "[sweep]") {
  const Plan plan = make_plan({"seed=1:2"});
  vipro::metrics::Summary s;
  s.dimensions = 2;
  s.convergence_step = s.settling_step = 10;
  s.consensus_value = {0.5, -0.25};
  const Record r = from_run(0, plan.assignment(0), s, {}, false);
  CHECK_FALSE(r.judged);
  CHECK(r.row.find(",0.5,-0.25,") != std::string::npos);
  CHECK(r.row.substr(r.row.size() - 3) == ",,\n");
  CHECK(header(plan.keys, false, 2).find(",consensus_value_x,consensus_value_y,") != std::string::npos);
  CHECK(header(plan.keys, false, 1).find(",consensus_value,drift,") != std::string::npos);
  const std::string table = summary_csv(plan, {r, from_run(1, plan.assignment(1), s, {}, false)});
  CHECK(table.substr(table.size() - 3) == ",,\n");  // the group's expected fractions: empty, not 0
}

TEST_CASE("vipro plot's y label carries the column's unit from the tables", "[sweep]") {
  CHECK(axis_label("convergence_step", false) == "convergence_step (step)");
  CHECK(axis_label("tracking_rms", false) == "tracking_rms (m)");
  CHECK(axis_label("converged", false) == "converged");      // a fraction once averaged: no unit
  CHECK(axis_label("network.delay", false) == "network.delay");  // a varied key: the tables do not know it
  CHECK(axis_label("first_hit", true) == "first_hit (step; median of the runs)");
  CHECK(axis_label("converged", true) == "converged (median of the runs)");  // as before the units
}

TEST_CASE("a physics sweep's robot columns, read back on resume, and their summary", "[sweep][physics]") {
  const Plan plan = make_plan({"seed=1:3"});
  auto robots_run = [&](std::int64_t run, std::vector<std::optional<double>> arrivals, std::int64_t robot_contacts,
                        std::int64_t wall_contacts, double clearance) {
    vipro::metrics::Summary s;
    s.consensus_value = {0.5};
    vipro::metrics::PhysicalSummary p;
    p.path_length = {1.0, 2.5 + static_cast<double>(run)};
    p.arrival_time = std::move(arrivals);
    p.robot_contacts = robot_contacts, p.wall_contacts = wall_contacts;
    p.min_robot_distance = 0.25 + clearance, p.min_robot_clearance = clearance, p.min_wall_clearance = 1.0;
    s.physics = p;
    return from_run(run, plan.assignment(run), s, {}, true);
  };
  std::vector<Record> made = {robots_run(0, {2.0, 7.5}, 0, 0, 0.02), robots_run(1, {3.0, std::nullopt}, 3, 1, -0.01),
                              robots_run(2, {4.0, 6.0}, 0, 2, 0.04)};
  const std::string head = header(plan.keys, true);
  CHECK(head.find(",collisions,path_length,robot_settling_time,robot_contacts,wall_contacts,min_clearance,") !=
        std::string::npos);
  CHECK(made[0].row.find(",0,3.5,7.5,0,0,0.02,") != std::string::npos);  // 0 collisions, 1 + 2.5 m, the last arrival
  CHECK(made[1].row.find(",4,4.5,,3,1,-0.01,") != std::string::npos);    // one robot never arrived: no settling time
  std::string rows;
  for (const Record& r : made) rows += r.row;
  const Kept k = read_partial(write_file("vipro_resume_physics.csv", head + rows), head, plan);
  REQUIRE(k.records.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    REQUIRE(k.records[i].robots);
    CHECK(k.records[i].robots->path_length == made[i].robots->path_length);
    CHECK(k.records[i].robots->settling_time == made[i].robots->settling_time);
    CHECK(k.records[i].robots->min_clearance == made[i].robots->min_clearance);
    CHECK(k.records[i].robots->wall_contacts == made[i].robots->wall_contacts);
  }
  // the summary of the kept rows is the summary of the runs: 2 of 3 arrived (settling 7.5 and 6:
  // median 6.75, p90 7.35), path lengths 3.5, 4.5, 5.5, contacts 3 and 3 in all, clearance down to -0.01
  const std::string s = summary_csv(plan, k.records);
  CHECK(s == summary_csv(plan, made));
  CHECK(s.substr(s.find('\n') + 1) == "3,0,0,0,,,,,,,0,,,0.666667,6.75,7.35,4.5,1,3,1,3,-0.01,0.02\n");  // none refused
  CHECK(s.find("all_arrived,robot_settling_time_median") != std::string::npos);
  // a sweep without robots keeps the summary it had
  CHECK(summary_csv(plan, {record(plan, 0, 1, 1)}).find("all_arrived") == std::string::npos);
}

TEST_CASE("a refused run: its values, verdict refused and the message on one line, the summary counts it apart", "[sweep]") {
  const Plan plan = make_plan({"network.delay=0,10", "seed=1:2"});
  const std::string head = header(plan.keys, true, 2);
  const Record bad = refused(1, plan.assignment(1), "s.toml:25:1: robot 7 starts at (1, 2) m,\n \"inside\"", true, 2);
  CHECK(bad.refused);
  CHECK_FALSE(bad.judged);
  // every field empty but the run, its values, the verdict and the error (quoted: a comma and quotes)
  CHECK(bad.row == "1,0,2,,,,,,,,,,,,refused,\"s.toml:25:1: robot 7 starts at (1, 2) m,  \"\"inside\"\"\",,,,,,,,,,,,,,\n");  // with the five robot columns
  CHECK(split_csv(head).size() == split_csv(bad.row.substr(0, bad.row.size() - 1)).size());
  SECTION("a resumed sweep keeps it as refused") {
    const Record first = refused(0, plan.assignment(0), "x", true, 2);
    const Kept k = read_partial(write_file("vipro_resume_refused.csv", head + first.row + bad.row), head, plan);
    REQUIRE(k.records.size() == 2);
    CHECK(k.records[1].refused);
    CHECK(k.records[1].error == "s.toml:25:1: robot 7 starts at (1, 2) m,  \"inside\"");
    CHECK(k.records[1].row == bad.row);
  }
  SECTION("the summary: runs that ran, and the refused apart, a group of refusals only has empty fractions") {
    std::vector<Record> records = {record(plan, 0, 10, 10), bad, refused(2, plan.assignment(2), "x", false, 1),
                                   refused(3, plan.assignment(3), "x", false, 1)};
    const std::string s = summary_csv(plan, records);
    CHECK(s.find("\n0,1,1,1,1,10,10,10,10,10,10,0,1,1\n") != std::string::npos);
    CHECK(s.find("\n10,0,2,,,,,,,,,,,\n") != std::string::npos);
  }
}

TEST_CASE("a CSV's number is the whole field: a NUL byte inside one is no end of it", "[sweep][csv]") {
  using namespace std::string_literals;
  vipro::app::CsvFile f(write_file("vipro_csv_nul.csv", "a,b\n2,0.5\n2\0junk,1\n"s));
  REQUIRE(f.next());
  CHECK(f.number(0) == 2.0);
  CHECK(f.number(1) == 0.5);
  REQUIRE(f.next());
  CHECK_THROWS_WITH(f.number(0), Catch::Contains("expected a number, found '2\\x00junk'"));
  CHECK(f.number(1) == 1.0);
}
