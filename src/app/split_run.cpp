// `mpirun -np R vipro run` with R > 1: one run split over the ranks (src/distributed,
// docs/distributed.md), its outputs written by rank 0 through write_run.
#include <bit>
#include <cstdint>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <span>

#include "commands.hpp"
#include "signals.hpp"
#include "split_rank.hpp"
#include "vipro/core/link_network.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/distributed/run.hpp"
#include "vipro/scene/error.hpp"
#include "vipro/scene/scene_file.hpp"
#include "sweep/ranks.hpp"

namespace vipro::app {

namespace fs = std::filesystem;

namespace {

// FNV-1a, as the sweep's fingerprint: a change to any byte shows (not a defence against tampering)
class Fnv {
 public:
  void add(const std::string& text) {
    for (unsigned char c : text) byte(c);
    byte(0);  // "ab" + "c" is not "a" + "bc"
  }
  void add(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) byte(static_cast<unsigned char>(v >> (8 * i)));
  }
  // a word at a time, with a shift so high bits reach low ones: for arrays of millions (a graph's
  // rows), eight times fewer steps than add()
  void fold(std::uint64_t word) {
    h_ = (h_ ^ word) * 0x100000001b3ull;
    h_ ^= h_ >> 29;
  }
  std::uint64_t value() const { return h_; }

 private:
  void byte(unsigned char c) { h_ = (h_ ^ c) * 0x100000001b3ull; }
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

// tests only: VIPRO_TEST_STOP_AFTER_RUN=R raises SIGINT on rank R once its run has ended whole and
// it begins to wait for rank 0's commit (rank 0: at its commit), the moment a signal cannot be
// timed to from outside (rank 0 writing its outputs)
void test_stop_while_waiting(int rank) {
  const char* r = std::getenv("VIPRO_TEST_STOP_AFTER_RUN");
  if (r && *r && std::atoi(r) == rank) std::raise(SIGINT);
}

}  // namespace

// The scene as `vipro run` loads it, from text read once: rank 0 loads it again after the run from
// the same text, so the model the outputs describe is the one that ran.
SplitRank::SplitRank(const RunOptions& o, const sweep::Ranks& ranks) : ranks_(ranks) {
  std::vector<std::string> sets = o.overrides;
  if (o.no_render) sets.emplace_back("render.enabled=false");  // as load_run_model
  // the memory budget holds per rank
  const std::string text = o.scene.empty() ? std::string() : scene::read_scene_text(o.scene);
  load_ = [file = o.scene, text, sets, given = o.overrides, r = ranks.size] {
    constexpr scene::Purpose run = scene::Purpose::run;
    scene::Model m = file.empty() ? scene::load_default(sets, run, r)
                                  : scene::load_string(text, fs::path(file).string(), sets, run, r);
    m.overrides = given;  // as load_run_model: what the user set
    return m;
  };
  model_.emplace(load_());
  fingerprint_ = fingerprint(*model_);
  // the scene by value (its text's layout and how a --set writes a number do not count), and what
  // it drew from the files it reads
  const scene::Model& m = *model_;
  Fnv f;
  f.add(m.values_fingerprint);
  for (double v : fingerprint_) f.add(std::bit_cast<std::uint64_t>(v));
  for (std::int64_t v : {std::int64_t{m.steps}, std::int64_t{m.seed}, std::int64_t{m.consensus.delay()},
                         std::int64_t{m.output.every}, std::int64_t{m.output.states}})
    f.add(static_cast<std::uint64_t>(v));
  loaded_ = f.value();
}

SplitRank::~SplitRank() = default;

namespace {

// the CSR rows (each row's senders in order), the weights' bits and the base delays: a few ms for
// 10^6 links
std::uint64_t links_hash(const core::Graph& g, std::span<const std::int32_t> delays) {
  Fnv f;
  for (std::int64_t o : g.offsets()) f.fold(static_cast<std::uint64_t>(o));
  for (std::int32_t j : g.neighbours()) f.fold(static_cast<std::uint32_t>(j));
  for (double w : g.weights()) f.fold(std::bit_cast<std::uint64_t>(w));
  for (std::int32_t d : delays) f.fold(static_cast<std::uint32_t>(d));
  return f.value();
}

}  // namespace

int SplitRank::agree_outputs(const std::function<int()>& code) {
  if (!outputs_pending_) return code();
  outputs_pending_ = false;
  test_stop_while_waiting(ranks_.rank);  // before code() reads the flag: a flag read earlier misses it
  const int all = distributed::agree_outputs(code);
  outputs_refused_ = all != ok;
  return all;
}

// what the run took from the whole model, to the bit: a second load that differs (a file the
// scene reads changed during the run) must not describe a run it did not make
std::vector<double> SplitRank::fingerprint(const scene::Model& m) {
  const core::Consensus& c = m.consensus;
  std::vector<double> f = {static_cast<double>(c.agents()), static_cast<double>(c.graph().edge_count()),
                           c.initial_disagreement()};
  for (double w : c.graph().weights()) f[1] += w;
  // which sender each link has, its weight's and its base delay's bits: a file rewired with the
  // same number of links and weights (0,1 made 0,2) changes only these. Two 32-bit halves, each
  // exact in a double
  const std::uint64_t links = links_hash(c.graph(), c.def().network.link_delay);
  f.push_back(static_cast<double>(links >> 32));
  f.push_back(static_cast<double>(links & 0xffffffffu));
  for (std::int32_t d = 0; d < c.dimensions(); ++d)
    for (double v : c.initial(d)) f.push_back(v);
  f.resize(std::min<std::size_t>(f.size(), 5 + 64));  // the first states are enough to tell a redraw
  return f;
}

metrics::Summary SplitRank::run(io::StatesWriter* states, sim::StepObserver* network) {
  auto part = std::make_unique<distributed::RankRun>(*model_, ranks_.rank, ranks_.size);
  model_.reset();  // the whole graph and x(0) go before the block's history is allocated
  std::optional<distributed::Measured> measured;
  try {
    measured.emplace(distributed::run(*part, states, [] { return interrupted(); }, network));
  } catch (const distributed::Interrupted&) {
    interrupted_ = true;
    throw;
  }
  part.reset();
  outputs_pending_ = true;
  if (ranks_.rank != 0) return {};
  model_.emplace(load_());
  if (fingerprint(*model_) != fingerprint_)
    throw InputError(model_->source, 0, 0, "the scene's files changed during the run; its outputs are not written");
  return distributed::summarise(*model_, *measured);
}

namespace {

// the exit code a rank's failed load of the scene stands for, as main gives it
int load_failure(const std::exception_ptr& failure) {
  try {
    std::rethrow_exception(failure);
  } catch (const InputError&) {
    return bad_input;
  } catch (const Stopped&) {
    return interrupted_exit;
  } catch (...) {
    return failed;
  }
}

}  // namespace

// `mpirun -np R vipro run` (R > 1): one run split over the ranks (docs/distributed.md). Every rank
// loads the scene (bad input: exit 2 on every rank, the message from rank 0 only); rank 0 writes
// the outputs and tells the others whether its setup let the run start.
int split_run(const RunOptions& o, const sweep::Ranks& ranks) {
  if (ranks.rank != 0) {
    std::optional<SplitRank> split;
    int loaded = ok;
    try {
      split.emplace(o, ranks);
    } catch (...) {
      loaded = load_failure(std::current_exception());  // rank 0 says why
    }
    if (loaded == ok && distributed::refusal(split->model(), ranks.size)) loaded = bad_input;
    const auto agreed = distributed::agree_loaded(loaded, split ? split->loaded_fingerprint() : 0);
    if (agreed.code != ok) return agreed.code;
    if (!agreed.same) {  // rank 0 says so: it prints before any rank exits (and mpirun ends the job)
      distributed::finish_together();
      return bad_input;
    }
    if (const int code = distributed::wait_for_start(); code != ok) return code;
    try {
      split->run(nullptr, nullptr);
    } catch (const distributed::Interrupted&) {
      distributed::finish_together();  // once rank 0 has put its output folder back as it was
      return interrupted_exit;
    } catch (const core::LinkLimit&) {  // a disk's, thrown on every rank: rank 0 says why
      distributed::finish_together();
      return failed;
    }
    // rank 0 has not committed its outputs yet: a stop flag raised since the last row still counts
    const int code = split->agree_outputs([] { return interrupted() ? interrupted_exit : ok; });
    if (code != ok) distributed::finish_together();  // once rank 0 has put its output folder back
    return code;
  }
  // the input is checked the same way on every rank: refused, every rank exits 2 at once
  std::optional<SplitRank> loaded;
  try {
    loaded.emplace(o, ranks);
  } catch (...) {
    distributed::agree_loaded(load_failure(std::current_exception()), 0);
    throw;  // main prints it
  }
  SplitRank& split = *loaded;
  const scene::Model& model = split.model();
  const auto why = distributed::refusal(model, ranks.size);
  const auto agreed = distributed::agree_loaded(why ? bad_input : ok, split.loaded_fingerprint());
  const int others = agreed.code;
  if (why) throw InputError(model.source, 0, 0, *why);
  if (others == interrupted_exit) throw Stopped();  // another rank was asked to stop while it loaded
  if (others != ok) {
    std::fprintf(stderr, "vipro: another MPI rank could not load the scene (do its files differ from rank 0's?)\n");
    return others;
  }
  if (!agreed.same) {  // another file, another --set: the blocks would not be one run's
    std::fprintf(stderr,
                 "vipro: the MPI ranks loaded different scenes (the values their scene files and --set give, or "
                 "the files a scene reads, differ); every rank must run the same one; nothing was written\n");
    distributed::finish_together();
    return bad_input;
  }
  // from here the others wait for the word to start: rank 0's setup failing tells them how; once
  // the run has ended whole, they wait for the agreement of the outputs (and end with rank 0)
  auto refuse = [&split](int code) {
    if (!distributed::start_announced()) distributed::start_all(code);
    split.agree_outputs(code);
    if (split.must_finish_together()) distributed::finish_together();  // the staging folder is gone
  };
  try {
    const fs::path dir = o.out.empty() ? fs::path("renders") / model.name : fs::path(o.out);
    const int code = write_run(model, {.dir = dir, .render = !o.no_render, .quiet = o.quiet, .split = &split}).exit_code;
    if (!distributed::start_announced()) distributed::start_all(code);  // stopped before the run: the others too
    if (split.must_finish_together()) distributed::finish_together();  // the staging folder is gone: the others may end
    return code;
  } catch (const InputError&) {
    refuse(bad_input);
    throw;
  } catch (const io::OutputRefused&) {
    refuse(bad_input);
    throw;
  } catch (const core::LinkLimit&) {  // a disk's, on every rank: the others end once the staging folder is gone
    distributed::finish_together();
    throw;
  } catch (...) {
    refuse(failed);
    throw;
  }
}

}  // namespace vipro::app
