#pragma once
// Internal to app: one rank of `mpirun -np R vipro run` (split_run.cpp). It holds the whole model
// only outside the run: before it, to build its block (distributed::RankRun) and to check the
// input; during the run only the block; after it, rank 0 loads the scene again from the same text
// for the outputs (metrics.json, the summary, graph.csv).
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "commands.hpp"
#include "sweep/ranks.hpp"
#include "vipro/io/writers.hpp"

namespace vipro::app {

class SplitRank {
 public:
  SplitRank(const RunOptions& options, const sweep::Ranks& ranks);  // InputError as load_run_model
  SplitRank(const SplitRank&) = delete;
  SplitRank& operator=(const SplitRank&) = delete;
  ~SplitRank();

  // the whole model: before run(), and on rank 0 after it (a reference to it does not outlive run())
  const scene::Model& model() const { return *model_; }
  // steps this rank's block (throws distributed::Interrupted); rank 0: the summary, from the whole
  // model loaded again (InputError when it differs from the one that ran)
  // network: rank 0's network.csv, or null
  metrics::Summary run(io::StatesWriter* states, sim::StepObserver* network);
  bool was_interrupted() const { return interrupted_; }  // run() threw distributed::Interrupted
  // what a run takes from the whole model (agents, links and their senders, weights and delays,
  // δ(0), the first states): rank 0's second load must give the first's
  static std::vector<double> fingerprint(const scene::Model& m);
  // what this rank loaded, for distributed::agree_loaded: the values its scene's keys held (the
  // file's and the --set's, by value: Model::values_fingerprint), and the numbers of the model it
  // drew from them (a graph or states file the text names)
  std::uint64_t loaded_fingerprint() const { return loaded_; }
  // every rank once run() returned, rank 0 before its commit (or on its way out): the ranks' codes
  // agreed (distributed::agree_outputs; `code` is asked once rank 0 is ready); once only, later
  // calls give code() back
  int agree_outputs(const std::function<int()>& code);
  int agree_outputs(int code) {
    return agree_outputs([code] { return code; });
  }
  // the ranks end together: an interrupt, or an agreement of the outputs that was not ok
  bool must_finish_together() const { return interrupted_ || outputs_refused_; }

 private:
  sweep::Ranks ranks_;
  std::function<scene::Model()> load_;
  std::optional<scene::Model> model_;
  std::vector<double> fingerprint_;
  std::uint64_t loaded_ = 0;
  bool interrupted_ = false;
  bool outputs_pending_ = false;  // the run ended whole; the ranks have not agreed on its outputs
  bool outputs_refused_ = false;
};

}  // namespace vipro::app
