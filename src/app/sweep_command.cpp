// vipro sweep: the Cartesian product of --vary values, run on a pool of threads (and over MPI
// ranks), one CSV row per run in run order whatever the thread and rank count. The pieces are in
// src/app/sweep/: the plan, the models, the dealing of runs to ranks, the ordered pool, the
// records and their CSV, the resume and the summary.
#include <unistd.h>

#include <algorithm>
#include <functional>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <deque>
#include <optional>
#include <filesystem>
#include <thread>

#include "commands.hpp"
#include "signals.hpp"
#include "sweep/fingerprint.hpp"
#include "sweep/models.hpp"
#include "sweep/plan.hpp"
#include "sweep/pool.hpp"
#include "sweep/ranks.hpp"
#include "sweep/record.hpp"
#include "sweep/resume.hpp"
#include "sweep/run_one.hpp"
#include "sweep/summary.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/io/files.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/sim/simulation.hpp"

#if VIPRO_HAVE_MPI
#include <mpi.h>
#endif

namespace vipro::app {

namespace fs = std::filesystem;

namespace {

using sweep::Record;

// SIGINT / SIGTERM inside a run: a long run ends at its next step (the pool takes Stopped as the
// sweep's interrupt), instead of holding the sweep until it is done
class StopWatch final : public sim::StepObserver {
 public:
  void on_step(const sim::StepView&) override { stop::throw_if_requested(); }
};

#if VIPRO_HAVE_MPI
constexpr int tag_row = 1, tag_failure = 2;

// rank 0's side: rows of the other ranks, each rank's in its run order
class RowInbox {
 public:
  RowInbox(const sweep::Plan& plan, const std::string& header, int ranks)
      : plan_(plan), header_(header), queues_(static_cast<std::size_t>(ranks)) {}
  // run's row from rank `from`; nullopt (and `failure` set) when that rank failed
  std::optional<Record> take(int from, std::int64_t run, std::string& failure) {
    auto& q = queues_[static_cast<std::size_t>(from)];
    while (q.empty()) {
      MPI_Status st;
      MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
      int n = 0;
      MPI_Get_count(&st, MPI_CHAR, &n);
      std::string msg(static_cast<std::size_t>(n), '\0');
      MPI_Recv(msg.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (st.MPI_TAG == tag_failure) {
        failure = "rank " + std::to_string(st.MPI_SOURCE) + ", " + msg;
        return std::nullopt;
      }
      queues_[static_cast<std::size_t>(st.MPI_SOURCE)].push_back(std::move(msg));
    }
    std::string row = std::move(q.front());
    q.pop_front();
    row.pop_back();  // the newline
    return sweep::parse_row(row, header_, plan_, run);
  }

 private:
  const sweep::Plan& plan_;
  const std::string& header_;
  std::vector<std::deque<std::string>> queues_;
};

// the other ranks' side: every row of this rank to rank 0, in order
int send_rows(sweep::OrderedPool& pool, const sweep::Dealing& dealing, std::int64_t runs) {
  for (std::int64_t p = 0;; ++p) {
    const std::int64_t run = dealing.owned(p);
    if (run >= runs) break;
    const auto rec = pool.take(run);
    if (!rec) {
      const std::string failure = pool.failure();
      MPI_Send(failure.data(), static_cast<int>(failure.size()), MPI_CHAR, 0, tag_failure, MPI_COMM_WORLD);
      return failed;
    }
    MPI_Send(rec->row.data(), static_cast<int>(rec->row.size()), MPI_CHAR, 0, tag_row, MPI_COMM_WORLD);
  }
  return ok;
}
#endif

// Where a sweep's files are: OUT, OUT.partial while it runs, and their fingerprints.
struct SweepFiles {
  fs::path out, partial, partial_fingerprint, fingerprint;
  explicit SweepFiles(const fs::path& o)
      : out(o), partial(o.string() + ".partial"), partial_fingerprint(partial.string() + ".fingerprint"),
        fingerprint(o.string() + ".fingerprint") {}
};

// Why --resume refuses (rank 0's message), or "" to go on.
std::string resume_refusal(const SweepFiles& f, bool finished, const sweep::Fingerprint& now) {
  const fs::path& file = finished ? f.fingerprint : f.partial_fingerprint;
  const auto earlier = sweep::Fingerprint::read(file);
  if (!earlier)
    return "--resume: " + file.string() + " is missing, so what " + (finished ? f.out : f.partial).string() +
           " holds cannot be checked; rerun without --resume";
  const std::string diff = now.difference(*earlier);
  if (diff.empty()) return "";
  return "--resume: this is not the sweep in " + (finished ? f.out : f.partial).string() + ": " + diff +
         "; rerun without --resume to start it again";
}

// the runs already done: in the partial file of a killed sweep, or all of them in a finished one,
// when the fingerprint says it is this sweep (rank 0 reads; every rank learns how many)
sweep::Kept resume_point(const SweepOptions& o, const SweepFiles& f, const sweep::Fingerprint& fingerprint,
                         const std::string& header, const sweep::Plan& plan, const sweep::Ranks& ranks) {
  sweep::Kept kept;
  kept.header_matches = true;
  std::int64_t start = 0;
  std::string refusal;
  if (ranks.rank == 0 && o.resume) {
    const bool finished = !fs::exists(f.partial) && fs::exists(f.out);
    if (finished || fs::exists(f.partial)) {
      refusal = resume_refusal(f, finished, fingerprint);
      kept = sweep::read_partial(finished ? f.out : f.partial, header, plan);
      start = kept.header_matches ? static_cast<std::int64_t>(kept.records.size()) : -1;
      if (finished && start != plan.runs) start = -1;
      if (!refusal.empty()) start = -2;
    }
  }
#if VIPRO_HAVE_MPI
  if (ranks.mpi) MPI_Bcast(&start, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
#endif
  if (start == -2) throw InputError(f.partial.string(), 0, 0, refusal.empty() ? "--resume refused (see rank 0)" : refusal);
  if (start < 0) throw InputError(f.partial.string(), 1, 1, "its header is not this sweep's: rerun without --resume");
  if (ranks.rank != 0) kept.records.resize(static_cast<std::size_t>(start));
  return kept;
}

// rows in run order from `take` until every run is in or take returns none (a failure or an
// interrupt); the rows are flushed whenever the next is not ready yet, so a killed sweep keeps
// every row written before it waited (a write per row was 10 000 writes for the paper's sweep)
template <class Take, class Ready>
void append_rows(std::vector<Record>& records, std::int64_t runs, Take& take, Ready& ready, io::AtomicFile& csv,
                 bool progress) {
  auto last_draw = std::chrono::steady_clock::now();
  while (static_cast<std::int64_t>(records.size()) < runs) {
    auto rec = take(static_cast<std::int64_t>(records.size()));
    if (!rec) break;
    csv.write(rec->row);
    records.push_back(std::move(*rec));
    if (static_cast<std::int64_t>(records.size()) == runs || !ready(static_cast<std::int64_t>(records.size())))
      csv.flush();
    if (progress && std::chrono::steady_clock::now() - last_draw > std::chrono::milliseconds(100)) {
      last_draw = std::chrono::steady_clock::now();
      std::fprintf(stderr, "\r%zu / %lld runs", records.size(), static_cast<long long>(runs));
    }
  }
  if (progress) std::fprintf(stderr, "\r%*s\r", 40, "");
}

// Without --with-physics the sweep turns the robots off, and a scene that cannot run without them
// ([[robot]] tables) is refused in the loader's words, which name physics.enabled, a key the user
// never set. When the same sweep would load with its robots, the refusal says what to do.
scene::Model with_robots_hint(const SweepOptions& o, const sweep::Plan& plan,
                              const std::function<scene::Model()>& load) {
  try {
    return load();
  } catch (const InputError& e) {
    if (o.with_physics) throw;
    std::vector<std::string> with_robots = o.overrides;
    with_robots.emplace_back("render.enabled=false");
    try {
      sweep::Models(o.scene, with_robots, plan).first_accepted();
    } catch (const InputError&) {
      throw e;  // refused with its robots too: the refusal is the scene's own
    }
    throw InputError(e.file(), e.line(), e.column(),
                     e.message() + "; vipro sweep leaves the robots out unless --with-physics, which this scene needs");
  }
}

int sweep_on(const SweepOptions& o, const sweep::Ranks& ranks) {
  // setup: the scene once, every listed value once, before any file
  const sweep::Plan plan = sweep::make_plan(o.vary);
  std::vector<std::string> base = o.overrides;
  if (!o.with_physics) base.emplace_back("physics.enabled=false");
  base.emplace_back("render.enabled=false");
  sweep::Models models(o.scene, base, plan);
  const scene::Model first = with_robots_hint(o, plan, [&] {
    models.validate_each_value();  // first: a bad value is named as the --vary it came from
    // the first run the loader accepts; none: exit 2, nothing written
    return models.first_accepted().second;
  });
  // varying the seed of a random graph without its own graph_seed draws a new graph per run too:
  // a study of the gain across seeds would compare graphs as well, without saying so
  const bool varies_seed = std::find(plan.keys.begin(), plan.keys.end(), "seed") != plan.keys.end();
  if (varies_seed && first.graph_uses_seed && !o.quiet && ranks.rank == 0)
    std::fprintf(stderr,
                 "warning: --vary seed also redraws the random graph of every run (network.graph_seed defaults to "
                 "seed); --set network.graph_seed=N keeps one graph and varies only the initial states\n");
  if (varies_seed && first.links_use_seed && !o.quiet && ranks.rank == 0)
    std::fprintf(stderr,
                 "note: --vary seed also redraws every link's losses, jitter and drawn delays (network.link_seed "
                 "defaults to seed); --set network.link_seed=N keeps one network and varies only the initial states\n");
  const fs::path out = o.out.empty() ? fs::path("renders") / first.name / "sweep.csv" : fs::path(o.out);
  if (fs::is_directory(out) || out.filename().empty() || out.filename() == "." || out.filename() == "..")
    throw InputError("--out", 0, 0, out.string() + " is a folder, expected a file name (as in " +
                                        (out / "sweep.csv").lexically_normal().string() + ")");
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool physics = o.with_physics;
  const std::string header = sweep::header(plan.keys, physics, first.consensus.dimensions());

  const bool writer = ranks.rank == 0;
  const SweepFiles files(out);
  const fs::path& partial = files.partial;
  const sweep::Fingerprint fingerprint =
      sweep::Fingerprint::of(models.source(), models.text(), o.overrides, o.vary, o.with_physics);
  fs::path summary_path = out;
  summary_path.replace_extension(".summary.csv");
  // every file the sweep renames onto is a regular file or absent, before anything is written
  std::optional<io::OutputLock> lock;
  if (writer) {
    for (const fs::path& f : {out, files.partial, files.partial_fingerprint, files.fingerprint, summary_path})
      io::refuse_unless_regular(f);
    if (!out.parent_path().empty()) io::ensure_directory(out.parent_path());
    lock.emplace(out, "this sweep's files", "the sweep's files");  // as a run's folder: one sweep at a time per --out
  }
  sweep::Kept kept = resume_point(o, files, fingerprint, header, plan, ranks);
  const sweep::Dealing dealing{.start = static_cast<std::int64_t>(kept.records.size()), .ranks = ranks};

  // run: the pool computes this rank's runs; rank 0 appends every row in run order
  const std::int32_t dimensions = first.consensus.dimensions();
  sweep::OrderedPool pool(jobs, dealing, plan.runs, [&](std::int64_t run) {
    return sweep::run_one(models, plan, run, physics, dimensions, [](const scene::Model& model) {
      StopWatch watch;
      sim::StepObserver* observers[] = {&watch};
      return sim::run(model, observers);
    });
  }, [] { return interrupted(); });
#if VIPRO_HAVE_MPI
  if (ranks.mpi && !writer) return send_rows(pool, dealing, plan.runs);
  RowInbox inbox(plan, header, ranks.size);
#endif
  std::string failure;
  auto take = [&](std::int64_t run) -> std::optional<Record> {
#if VIPRO_HAVE_MPI
    if (const int from = dealing.owner(run); ranks.mpi && from != 0) return inbox.take(from, run, failure);
#endif
    auto rec = pool.take(run);
    if (!rec) failure = pool.failure();
    return rec;
  };
  auto ready = [&](std::int64_t run) {
#if VIPRO_HAVE_MPI
    if (ranks.mpi && dealing.owner(run) != 0) return false;  // another rank's: flush before waiting for it
#endif
    return pool.ready(run);
  };
  std::vector<Record> records = std::move(kept.records);
  const bool finished = static_cast<std::int64_t>(records.size()) == plan.runs;  // resumed, nothing left
  // the partial file survives a failure or an interrupt for --resume; renamed onto out when complete
  std::optional<io::AtomicFile> csv;
  if (!finished) csv.emplace(out, io::AtomicFile::Resume{.partial = partial, .keep_bytes = dealing.start > 0 ? kept.bytes : 0});
  if (dealing.start == 0 && csv) {  // a new sweep: what it is, beside its partial file
    io::write_file(files.partial_fingerprint, fingerprint.text());
    csv->write(header);
  }
  if (csv) append_rows(records, plan.runs, take, ready, *csv, !o.quiet && ::isatty(STDERR_FILENO));
  const auto written = static_cast<std::int64_t>(records.size());
  if (!failure.empty()) {
    std::fprintf(stderr, "%s\n", failure.c_str());
#if VIPRO_HAVE_MPI
    if (ranks.mpi) MPI_Abort(MPI_COMM_WORLD, failed);
#endif
    return failed;
  }
  if (written < plan.runs) {
    std::fprintf(stderr, "interrupted: %lld of %lld runs are in %s; --resume continues\n",
                 static_cast<long long>(written), static_cast<long long>(plan.runs), partial.c_str());
    return interrupted_exit;
  }
  if (csv) {
    csv->commit();
    io::refuse_unless_regular(files.fingerprint);
    if (::rename(files.partial_fingerprint.c_str(), files.fingerprint.c_str()) != 0) {
      const int e = errno;
      throw io::OutputError(files.fingerprint.string() + ": cannot rename into place: " + std::strerror(e));
    }
  }

  const std::string summary = sweep::summary_csv(plan, records);
  io::write_file(summary_path, summary);
  // some runs' scenes refused: the sweep is done (exit 0), and says so even with --quiet
  const auto refused = std::count_if(records.begin(), records.end(), [](const Record& r) { return r.refused; });
  if (refused > 0) {
    const auto first_refused = std::find_if(records.begin(), records.end(), [](const Record& r) { return r.refused; });
    std::fprintf(stderr, "warning: %lld of %lld runs were refused (verdict \"refused\", the reason in the error column; "
                 "run %lld first: %s)\n", static_cast<long long>(refused), static_cast<long long>(plan.runs),
                 static_cast<long long>(first_refused->run), first_refused->error.c_str());
  }
  if (!o.quiet) {
    std::printf("%lld runs (%lld run now) x %d threads x %d processes -> %s\n", static_cast<long long>(plan.runs),
                static_cast<long long>(plan.runs - dealing.start), jobs, ranks.size, out.c_str());
    std::printf("%s", summary.c_str());
  }
  return ok;
}

}  // namespace

int sweep_command(const SweepOptions& o) {
  sweep::MpiSession session;
  if (session.ranks().rank == 0) return sweep_on(o, session.ranks());
  // other ranks: the same validation, but only rank 0 speaks
  try {
    return sweep_on(o, session.ranks());
  } catch (const InputError&) {
    return bad_input;
  } catch (const std::exception&) {
    return failed;
  }
}

}  // namespace vipro::app
