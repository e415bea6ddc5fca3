// `mpirun -np R vipro run` with R > 1: one run split over the ranks (src/distributed,
// docs/distributed.md), its outputs written by rank 0 through write_run.
#include <optional>

#include "commands.hpp"
#include "signals.hpp"
#include "vipro/distributed/run.hpp"
#include "vipro/scene/error.hpp"
#include "sweep/ranks.hpp"

namespace vipro::app {

namespace fs = std::filesystem;

// `mpirun -np R vipro run` (R > 1): one run split over the ranks (docs/distributed.md). Every rank
// loads the scene (bad input: exit 2 on every rank, the message from rank 0 only); rank 0 writes
// the outputs and tells the others whether its setup let the run start.
int split_run(const RunOptions& o, const sweep::Ranks& ranks) {
  if (ranks.rank != 0) {
    std::optional<scene::Model> model;
    try {
      model.emplace(load_run_model(o));
    } catch (const InputError&) {
      return bad_input;  // rank 0 says why
    }
    if (distributed::refusal(*model, ranks.size)) return bad_input;
    if (const int code = distributed::wait_for_start(); code != ok) return code;
    try {
      distributed::run(*model, nullptr, [] { return interrupted(); });
    } catch (const distributed::Interrupted&) {
      return interrupted_exit;
    }
    return ok;
  }
  // the input is checked the same way on every rank: refused, every rank exits 2 at once
  const scene::Model model = load_run_model(o);
  if (const auto why = distributed::refusal(model, ranks.size)) throw InputError(model.source, 0, 0, *why);
  // from here the others wait for the word to start: rank 0's setup failing tells them how
  auto refuse = [](int code) {
    if (!distributed::start_announced()) distributed::start_all(code);
  };
  try {
    const fs::path dir = o.out.empty() ? fs::path("renders") / model.name : fs::path(o.out);
    return write_run(model, {.dir = dir, .render = !o.no_render, .quiet = o.quiet, .split = true}).exit_code;
  } catch (const InputError&) {
    refuse(bad_input);
    throw;
  } catch (const io::OutputRefused&) {
    refuse(bad_input);
    throw;
  } catch (...) {
    refuse(failed);
    throw;
  }
}

}  // namespace vipro::app
