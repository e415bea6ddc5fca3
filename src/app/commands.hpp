#pragma once
// The `vipro` subcommands. Each one validates all of its input first (setup) and only then
// creates files (run), so bad input (exit 2) never leaves anything behind.

#include <filesystem>
#include <span>
#include <optional>
#include <string>
#include <vector>

#include "vipro/metrics/metrics.hpp"
#include "vipro/scene/scene.hpp"
#include "vipro/sim/simulation.hpp"

namespace vipro::app {

namespace sweep {
struct Ranks;
}

enum Exit : int { ok = 0, failed = 1, bad_input = 2, interrupted_exit = 130 };  // 130: 128 + SIGINT

struct RunOptions {
  std::string scene;                   // empty: the built-in default
  std::string out;                     // empty: renders/<name>
  std::vector<std::string> overrides;  // --set KEY=VALUE
  bool no_render = false;
  bool quiet = false;
};

struct CheckOptions {
  std::vector<std::string> paths;
  std::string figures;  // non-empty: write DIR/check.png (and .svg) with every run's states side by side
  std::vector<std::string> formats;  // --format: the check figure's (default png and svg)
  std::vector<std::string> overrides;
  bool quiet = false;
};

struct AnalyzeOptions {
  std::string scene;                   // empty: the built-in default
  std::vector<std::string> overrides;
  std::vector<std::string> maps;       // gain=LO:HI:N, delay=LO:HI:N
  std::string out;                     // folder of the stability map (default renders/<name>)
  std::optional<int> ranks;            // --ranks R: the memory per rank of a run split over R MPI ranks
  bool json = false;
  std::string* json_out = nullptr;     // set: the JSON report goes here, not to stdout (Python)
};

struct SweepOptions {
  std::string scene;
  std::vector<std::string> vary;       // KEY=LIST
  std::vector<std::string> overrides;  // --set, for every run
  std::string out;                     // CSV file (default renders/<name>/sweep.csv)
  int jobs = 0;                        // 0: every core
  bool resume = false;
  bool with_physics = false;
  bool quiet = false;
};

struct PlotOptions {
  std::string source;                // a sweep's CSV (or its summary), or a run's folder
  std::string x, y, group;           // a sweep: the varied key, the column, the grouping key
  bool log_x = false, log_y = false;
  std::vector<std::string> formats;  // png, svg, pdf (default: png and svg, or the run's scene's)
  std::vector<double> size;          // WIDTH HEIGHT in inches
  std::optional<double> dpi;         // the PNG's pixels per inch
  std::string out;                   // a sweep: the figure's path without extension; a run: a folder
  std::string scene;                 // a run: the scene file for what its files lack
  std::vector<std::string> figures;  // a run: which figures (default: all it has)
  bool quiet = false;
};

int run_command(const RunOptions& options);
// the scene `vipro run` runs: the file (or the default) with the overrides
scene::Model load_run_model(const RunOptions& options);
// `mpirun -np R vipro run` with R > 1 (split_run.cpp, built with MPI): every rank calls it
int split_run(const RunOptions& options, const sweep::Ranks& ranks);
int plot_command(const PlotOptions& options);

// What `vipro run` does with a loaded model: its outputs written into `dir` as one transaction
// (a staging folder swapped in whole; an error or an exception from an observer leaves `dir` as it
// was), with the caller's observers seeing every step after the writers' interrupt check.
struct RunTarget {
  std::filesystem::path dir;
  bool render = true;   // frames and video, when the scene renders
  bool quiet = false;   // no summary or warnings on stdout/stderr
  // rank 0 of a run split over MPI ranks (src/distributed): its block in place of sim::run, and
  // the whole model after the run from it (split_rank.hpp)
  class SplitRank* split = nullptr;
};
struct RunOutcome {
  int exit_code = 0;           // ok, failed (an expectation or the render), interrupted_exit
  metrics::Summary summary;
  std::filesystem::path kept;  // where the outputs are (dir, or beside it when incomplete)
  std::string render_note;     // what the renderer had to say, if anything
};
RunOutcome write_run(const scene::Model& model, const RunTarget& target,
                     std::span<sim::StepObserver* const> extra = {});
int sweep_command(const SweepOptions& options);
int analyze_command(const AnalyzeOptions& options);
int check_command(const CheckOptions& options);

// one-line descriptions shared by run and check
std::string describe_gain(const scene::Model& model);
std::string describe_network(const scene::Model& model);
std::string describe_delay(const scene::Model& model);  // "50", "15..25+j5"
std::string describe_loss(const scene::Model& model);   // "", "5 % loss", "bursty loss (4.8 % on average)"
std::string describe_law(const scene::Model& model);   // "", ", second order (T 0.5, damping 4)"
std::string describe_caption(const scene::Model& model);  // parts joined by " · " (the frame's caption)
// the [expect] checks that did not pass, in one line ("" when all did): "expected first-hit <= 10,
// found first-hit 466; physical_converged = true not checked (physics off)"
std::string describe_failures(const std::vector<metrics::Check>& checks);

}  // namespace vipro::app
