#pragma once
// What `vipro analyze` finds about a scene, computed once (analyze_report.cpp) and then written
// as text or as JSON (analyze_format.cpp): the graph's spectrum, the stability limit, ρ and the
// slowest mode at the scene's gains, the best constant gain, and the measured run beside them.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vipro/analysis/spectrum.hpp"
#include "vipro/metrics/verdict.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::app {

// ρ and the slowest mode at one constant gain
struct GainReport {
  double gain = 0.0;
  analysis::Radius radius;
  double predicted_steps = 0.0;  // for δ(0) to fall to τ at the rate ρ alone (inf: never)
  std::string slowest_mode;      // in words
  // the scene's own constant gain only: the settling step from the initial state's modes
  std::optional<analysis::SettlingPrediction> settling;
};

// `--ranks R` (R > 1) of a fixed graph: how the split run cuts it (analyze_partition.cpp)
struct PartitionReport {
  std::string order;                      // "index", "rcm" or "index (rcm not narrower)" (distributed::choose_order)
  std::int64_t bandwidth = 0;             // of that order: the largest distance in it of two linked agents
  std::vector<std::int64_t> halo_agents;  // per rank: the other blocks' agents its own agents hear
  std::int64_t messages = 0;              // per halo exchange, over all ranks (one per neighbour rank)
  std::int64_t values_per_row = 0;        // per exchange and row of history, over all ranks (× D coordinates)
};
PartitionReport partition_report(const scene::Model& m, int ranks);

// `--ranks R`: the memory the budget counts, one process or per rank of a split run
struct MemoryReport {
  scene::MemoryEstimate estimate;
  double limit_gib = 0.0;      // memory_limit_gib
  std::string not_analysed;    // why the spectrum was not analysed (only the memory reported), or ""
  // topology disk: a split run keeps every agent's delay history on every rank, and the radio's
  // links are not known before the run (the estimate counts none of them)
  bool disk = false;
  // R > 1: what the split run refuses (distributed::refusal, its own words), nullopt when it runs
  std::optional<std::string> split_refused;
  std::optional<PartitionReport> partition;  // R > 1, a fixed graph
  bool fits() const { return estimate.rank_gib <= limit_gib && !split_refused; }
};

struct AnalyzeReport {
  std::string scene;
  std::string network;  // describe_network's words
  std::int32_t agents = 0;
  std::string topology;
  bool neighbor = true;  // the neighbor law (else the full law)
  std::int32_t delay = 0;  // the base delay d the model is analysed at
  // the fewest and most steps a message may take, as metrics.json has them (core::NetworkDef::delay_range)
  std::int32_t delay_min = 0, delay_max = 0;
  bool per_link_delays = false;
  analysis::Spectrum spectrum;
  double threshold = 0.0, initial_disagreement = 0.0;  // τ and δ(0)
  // the run itself
  std::optional<std::int64_t> convergence_step, settling_step;
  metrics::Verdict verdict = metrics::Verdict::settled;
  std::vector<std::string> ignored;  // what the linear analysis leaves out, in words
  // the limits: the neighbor law's convexity bound and stability limit, the full law's a*(d)
  bool closed_form = false;  // the limit is a*(d) = 2 sin(π/(2(2d+1)))/λ_max
  double convexity = 0.0;    // 1/Δ_max
  double search_upper = 0.0;  // the largest gain the best constant gain was searched up to
  analysis::CriticalGain limit;
  // at the scene's constant gain, or an adaptive gain's max and min
  std::optional<GainReport> constant, at_max, at_min;
  analysis::BestGain best;
  double best_predicted_steps = 0.0;
  // the stability map's files (--map), once written
  struct MapFiles {
    std::string csv;
    std::vector<std::pair<std::string, std::string>> figures;  // extension, path
    std::string listed;  // the figures as the text lists them
  };
  std::optional<MapFiles> map;
  std::optional<MemoryReport> memory;  // --ranks
};

// the report of model (physics and render off); stage tells what it is doing, for the terminal
AnalyzeReport analyse(const scene::Model& model, const std::function<void(const std::string&)>& stage);

std::string report_text(const AnalyzeReport& r);
// "%.6g"; "not resolved" for a NaN ρ (one the method could not vouch for), "inf"
std::string report_number(double v);
// a spectral radius or a per-step factor: as report_number, but never "1" for a number that is not 1
// (core::factor_text)
std::string report_factor(double v);
nlohmann::ordered_json report_json(const AnalyzeReport& r);
// the memory report (analyze_memory.cpp): a line of the text report, a member of the JSON one, and
// the whole report when the spectrum is beyond the analysis
std::string memory_text(const MemoryReport& m);
nlohmann::ordered_json memory_json(const MemoryReport& m);
nlohmann::ordered_json partition_json(const PartitionReport& p);
std::string memory_only_text(const std::string& head, const MemoryReport& m);
nlohmann::ordered_json memory_only_json(const std::string& scene, const MemoryReport& m);

}  // namespace vipro::app
