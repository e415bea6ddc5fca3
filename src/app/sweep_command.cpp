// vipro sweep: the Cartesian product of --vary values, run on a pool of threads, one CSV row per
// run in run order whatever the thread count.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <cerrno>
#include <cstring>
#include <thread>

#include "commands.hpp"
#include "sweep.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/sim/simulation.hpp"

#if VIPRO_HAVE_MPI
#include <mpi.h>
#endif

namespace vipro::app {

namespace fs = std::filesystem;

namespace {

// This process's place in an MPI launch (mpirun, srun); one process of one otherwise.
struct Ranks {
  int rank = 0, size = 1;
  bool mpi = false;
};

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

#if VIPRO_HAVE_MPI
struct MpiSession {
  Ranks ranks;
  MpiSession() {
    if (!launched_by_mpi()) return;
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &ranks.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks.size);
    ranks.mpi = ranks.size > 1;
    initialised = true;
  }
  ~MpiSession() {
    if (initialised) MPI_Finalize();
  }
  bool initialised = false;
};
constexpr int tag_row = 1, tag_failure = 2;
#else
struct MpiSession {
  MpiSession() {
    if (launched_by_mpi())
      std::fprintf(stderr, "warning: launched by MPI, but this vipro was built without MPI (VIPRO_WITH_MPI): "
                           "every process runs the whole sweep\n");
  }
  Ranks ranks;
};
#endif

// runs are dealt to ranks in blocks of this many, round robin
constexpr std::int64_t block = 16;

// SIGINT / SIGTERM during a sweep: stop taking runs, flush the rows finished in order, exit 130.
// (A signal is process-wide by nature; this flag is the only state the handler touches.)
volatile std::sig_atomic_t interrupted = 0;
extern "C" void on_interrupt(int) { interrupted = 1; }

struct InterruptGuard {
  using Handler = void (*)(int);
  Handler old_int, old_term;
  InterruptGuard() : old_int(std::signal(SIGINT, on_interrupt)), old_term(std::signal(SIGTERM, on_interrupt)) {
    interrupted = 0;
  }
  ~InterruptGuard() {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  }
};

}  // namespace

std::vector<std::string> expand_values(const std::string& list, const std::string& where, std::size_t offset) {
  std::vector<std::string> out;
  // LO:HI (whole numbers, inclusive) or LO:HI:N (N values evenly spaced, inclusive)
  if (list.find(':') != std::string::npos && list.find(',') == std::string::npos && list.find('[') == std::string::npos) {
    double lo = 0, hi = 0;
    long long n = 0;
    char tail = 0;
    const int got = std::sscanf(list.c_str(), "%lf:%lf:%lld%c", &lo, &hi, &n, &tail);
    if (got == 2 && lo == std::floor(lo) && hi == std::floor(hi) && hi >= lo && hi - lo < 1e7) {
      for (long long v = static_cast<long long>(lo); v <= static_cast<long long>(hi); ++v) out.push_back(std::to_string(v));
      return out;
    }
    if (got == 3 && n >= 1 && n <= 10'000'000 && hi >= lo && std::isfinite(lo) && std::isfinite(hi)) {
      for (long long i = 0; i < n; ++i) {
        std::string s;
        io::append_number(s, n == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1));
        out.push_back(s);
      }
      return out;
    }
    throw InputError(where, 1, static_cast<std::int64_t>(offset) + 1,
                     "expected LO:HI (whole numbers, inclusive), LO:HI:N (N values), or a comma-separated list");
  }
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = list.find(',', start);
    const std::string item = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw InputError(where, 1, static_cast<std::int64_t>(offset + start) + 1, "empty value in the list");
    out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

SweepPlan plan_sweep(const std::vector<std::string>& vary) {
  SweepPlan p;
  for (std::size_t i = 0; i < vary.size(); ++i) {
    const std::string& v = vary[i];
    const std::string where = "--vary[" + std::to_string(i + 1) + "] '" + v + "'";
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError(where, 1, 1, "expected KEY=LIST, for example seed=0:999");
    const std::string key = v.substr(0, eq);
    if (std::find(p.keys.begin(), p.keys.end(), key) != p.keys.end())
      throw InputError(where, 1, 1, "the key '" + key + "' is varied twice");
    p.keys.push_back(key);
    p.values.push_back(expand_values(v.substr(eq + 1), where, eq + 1));
  }
  p.runs = 1;
  for (const auto& vals : p.values) {
    if (p.runs > 100'000'000 / static_cast<std::int64_t>(vals.size()))
      throw InputError("--vary", 0, 0, "more than 10^8 runs: narrow the lists");
    p.runs *= static_cast<std::int64_t>(vals.size());
  }
  return p;
}

std::vector<std::string> SweepPlan::assignment(std::int64_t run) const {
  std::vector<std::string> out(keys.size());
  for (std::size_t k = keys.size(); k-- > 0;) {  // the last --vary varies fastest
    const auto n = static_cast<std::int64_t>(values[k].size());
    out[k] = values[k][static_cast<std::size_t>(run % n)];
    run /= n;
  }
  return out;
}

std::string sweep_header(const SweepPlan& p, bool physics) {
  std::string h = "run";
  for (const auto& k : p.keys) h += "," + k;
  h += ",converged,convergence_step,settled,settling_step,final_disagreement,consensus_value,drift,diverged,"
       "divergence_step,threshold";
  if (physics) h += ",physical_convergence_step,physical_settling_step,tracking_rms,tracking_max,collisions";
  return h + ",expected,expected_if_settled\n";
}

namespace {

std::string csv_field(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string step_field(const std::optional<std::int64_t>& s) { return s ? std::to_string(*s) : std::string(); }

std::string number_field(double v) {
  if (!std::isfinite(v)) return "";
  std::string s;
  io::append_number(s, v);
  return s;
}

}  // namespace

// the scene's [expect] for this run: as written (first-hit), and with every first-hit claim judged
// on the settling step instead; physical claims are left out when the robots did not run
std::pair<bool, bool> expectations(const metrics::ExpectDef& e, const metrics::Summary& s) {
  const metrics::ExpectDef& consensus_only = e;  // physical checks are skipped without robots
  auto all = [](const std::vector<metrics::Check>& c) {
    return std::all_of(c.begin(), c.end(), [](const metrics::Check& x) { return x.pass; });
  };
  metrics::Summary settled = s;
  settled.convergence_step = s.settling_step;
  return {all(metrics::evaluate(consensus_only, s)), all(metrics::evaluate(consensus_only, settled))};
}

std::string sweep_row(std::int64_t run, const std::vector<std::string>& values, const metrics::Summary& s,
                      const metrics::ExpectDef& expect, bool physics) {
  std::string r = std::to_string(run);
  for (const auto& v : values) r += "," + csv_field(v);
  r += s.converged() ? ",true," : ",false,";
  r += step_field(s.convergence_step);
  r += s.settled() ? ",true," : ",false,";
  r += step_field(s.settling_step) + ",";
  r += number_field(s.final_disagreement) + ",";
  r += (s.consensus_value.empty() ? std::string() : number_field(s.consensus_value[0])) + ",";
  r += (s.diverged ? std::string() : number_field(s.drift)) + ",";
  r += s.diverged ? "true," : "false,";
  r += step_field(s.divergence_step) + ",";
  r += number_field(s.threshold);
  if (physics) {
    const auto& p = s.physics;
    r += "," + (p ? step_field(p->convergence_step) : "") + "," + (p ? step_field(p->settling_step) : "") + "," +
         (p ? number_field(p->tracking_rms) : "") + "," + (p ? number_field(p->tracking_max) : "") + "," +
         (p ? std::to_string(p->robot_contacts + p->wall_contacts) : "");
  }
  const auto [held, held_settled] = expectations(expect, s);
  r += held ? ",true" : ",false";
  r += held_settled ? ",true" : ",false";
  return r + "\n";
}

// rows of a .partial file that are complete and numbered 0, 1, 2, ...; -1 if the header differs
std::int64_t complete_rows(const fs::path& file, const std::string& header, std::uintmax_t& good_bytes) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  good_bytes = 0;
  if (!std::getline(in, line) || line + "\n" != header) return -1;
  good_bytes = header.size();
  std::int64_t n = 0;
  while (std::getline(in, line)) {
    if (in.eof()) break;  // no newline: a row cut short by the kill
    if (line.substr(0, line.find(',')) != std::to_string(n)) break;
    good_bytes += line.size() + 1;
    ++n;
  }
  return n;
}

namespace {

struct Group {
  std::int64_t count = 0, converged = 0, settled = 0, expected = 0, expected_settled = 0;
  std::vector<double> hit, set;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

// the summary per group of the non-seed keys, read back from the finished CSV
std::string summarise(const fs::path& file, const SweepPlan& p) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::size_t> group_cols;
  for (std::size_t k = 0; k < p.keys.size(); ++k)
    if (p.keys[k] != "seed") group_cols.push_back(k + 1);
  const std::size_t conv = p.keys.size() + 1, hit = conv + 1, set_flag = conv + 2, set = conv + 3;
  std::map<std::string, Group> groups;
  std::vector<std::string> order;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) f.push_back(cur), cur.clear();
      else cur += c;
    }
    f.push_back(cur);
    std::string key;
    for (std::size_t c : group_cols) key += (key.empty() ? "" : ",") + f[c];
    if (!groups.count(key)) order.push_back(key);
    Group& g = groups[key];
    ++g.count;
    if (f[conv] == "true") ++g.converged, g.hit.push_back(std::stod(f[hit]));
    if (f[set_flag] == "true") ++g.settled, g.set.push_back(std::stod(f[set]));
    if (f[f.size() - 2] == "true") ++g.expected;
    if (f[f.size() - 1] == "true") ++g.expected_settled;
  }
  std::string head;
  for (std::size_t c : group_cols) head += p.keys[c - 1] + ",";
  std::string out = head + "runs,converged,settled,first_hit_p10,first_hit_median,first_hit_p90,settled_p10,settled_median,"
                           "settled_p90,expected,expected_if_settled\n";
  auto short_number = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  auto q = [&](const std::vector<double>& v, double x) {
    return std::isnan(quantile(v, x)) ? std::string() : short_number(quantile(v, x));
  };
  auto number_field = short_number;
  for (const auto& key : order) {
    const Group& g = groups[key];
    out += (key.empty() ? "" : key + ",") + std::to_string(g.count) + "," +
           number_field(static_cast<double>(g.converged) / static_cast<double>(g.count)) + "," +
           number_field(static_cast<double>(g.settled) / static_cast<double>(g.count)) + "," + q(g.hit, 0.1) + "," +
           q(g.hit, 0.5) + "," + q(g.hit, 0.9) + "," + q(g.set, 0.1) + "," + q(g.set, 0.5) + "," + q(g.set, 0.9) + "," +
           number_field(static_cast<double>(g.expected) / static_cast<double>(g.count)) + "," +
           number_field(static_cast<double>(g.expected_settled) / static_cast<double>(g.count)) + "\n";
  }
  return out;
}

}  // namespace

namespace {

int sweep_on(const SweepOptions& o, const Ranks& ranks) {
  // setup: the scene once, every listed value once, before any file
  std::string text;
  std::string source = "<default>";
  if (!o.scene.empty()) {
    std::ifstream in(o.scene, std::ios::binary);
    if (!in || fs::is_directory(o.scene)) throw InputError(o.scene, 0, 0, "cannot read the scene file");
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
    source = o.scene;
  }
  const SweepPlan plan = plan_sweep(o.vary);
  std::vector<std::string> base = o.overrides;
  if (!o.with_physics) base.emplace_back("physics.enabled=false");
  base.emplace_back("render.enabled=false");
  auto load = [&](const std::vector<std::string>& values) {
    std::vector<std::string> sets = base;
    for (std::size_t k = 0; k < plan.keys.size(); ++k) sets.push_back(plan.keys[k] + "=" + values[k]);
    return o.scene.empty() ? scene::load_default(sets) : scene::load_string(text, source, sets);
  };
  // Seeds only redraw x(0): each combination of the other keys is parsed once and reseeded
  // (parsing costs about twice a 2000-step run of the ring of 6).
  const auto seed_key = std::find(plan.keys.begin(), plan.keys.end(), "seed");
  const auto seed_index = static_cast<std::size_t>(seed_key - plan.keys.begin());
  std::mutex cache_mutex;
  std::map<std::vector<std::string>, std::shared_ptr<const scene::Model>> cache;
  auto model_for = [&](const std::vector<std::string>& values) -> scene::Model {
    if (seed_key == plan.keys.end()) return load(values);
    std::vector<std::string> rest = values;
    rest[seed_index] = plan.values[seed_index][0];
    std::shared_ptr<const scene::Model> base_model;
    {
      std::lock_guard lock(cache_mutex);
      auto it = cache.find(rest);
      if (it != cache.end()) base_model = it->second;
    }
    if (!base_model) {
      base_model = std::make_shared<const scene::Model>(load(rest));
      std::lock_guard lock(cache_mutex);
      cache.emplace(rest, base_model);
    }
    auto again = scene::reseed(*base_model, static_cast<std::uint32_t>(std::stoull(values[seed_index])));
    return again ? std::move(*again) : load(values);
  };
  const scene::Model first = load(plan.assignment(0));
  for (std::size_t k = 0; k < plan.keys.size(); ++k)
    for (const std::string& v : plan.values[k]) {
      std::vector<std::string> sets = base;
      sets.push_back(plan.keys[k] + "=" + v);
      if (o.scene.empty())
        scene::load_default(sets);
      else
        scene::load_string(text, source, sets);
    }
  const fs::path out = o.out.empty() ? fs::path("renders") / first.name / "sweep.csv" : fs::path(o.out);
  if (fs::is_directory(out)) throw InputError("--out", 0, 0, out.string() + " is a folder, expected a file name");
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool physics = o.with_physics;
  const std::string header = sweep_header(plan, physics);

  // resume where a killed sweep stopped (rank 0 owns the file)
  const bool writer = ranks.rank == 0;
  const fs::path partial = out.string() + ".partial";
  std::int64_t start = 0;
  if (writer) {
    if (!out.parent_path().empty()) io::ensure_directory(out.parent_path());
    std::uintmax_t good = 0;
    if (o.resume && fs::exists(partial)) {
      start = complete_rows(partial, header, good);
      if (start >= 0) fs::resize_file(partial, good);  // drop a half-written row
    } else if (o.resume && fs::exists(out)) {
      start = plan.runs;  // already complete
    }
  }
#if VIPRO_HAVE_MPI
  if (ranks.mpi) MPI_Bcast(&start, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
#endif
  if (start < 0) throw InputError(partial.string(), 1, 1, "its header is not this sweep's: rerun without --resume");
  // which runs this process computes: blocks dealt round robin over the ranks
  auto owner = [&](std::int64_t run) { return static_cast<int>(((run - start) / block) % ranks.size); };
  auto owned = [&](std::int64_t p) {  // this rank's p-th run
    const std::int64_t b = p / block;
    return start + (b * ranks.size + ranks.rank) * block + p % block;
  };
  std::FILE* f = nullptr;
  if (writer && start < plan.runs) {
    f = std::fopen(partial.c_str(), start > 0 ? "ab" : "wb");
    if (!f) throw io::OutputError(partial.string() + ": cannot open: " + std::strerror(errno));
    if (start == 0) std::fputs(header.c_str(), f);
  }

  // run: workers take run indices in order; the writer appends rows in index order
  std::mutex m;
  std::condition_variable cv;
  std::map<std::int64_t, std::string> done;
  std::atomic<std::int64_t> next{0};  // this rank's next run, counted in owned() positions
  std::atomic<bool> stop{false};
  std::string failure;
  auto worker = [&] {
    for (;;) {
      const std::int64_t run = owned(next.fetch_add(1));
      if (run >= plan.runs || stop || interrupted) return;
      std::string row;
      try {
        const auto values = plan.assignment(run);
        const scene::Model model = model_for(values);
        row = sweep_row(run, values, sim::run(model), model.expect, physics);
      } catch (const std::exception& e) {
        std::lock_guard lock(m);
        if (failure.empty()) failure = "run " + std::to_string(run) + ": " + e.what();
        stop = true;
      }
      {
        std::lock_guard lock(m);
        done.emplace(run, std::move(row));
      }
      cv.notify_all();
    }
  };
  const InterruptGuard guard;
  std::vector<std::thread> pool;
  for (int t = 0; t < jobs && start < plan.runs; ++t) pool.emplace_back(worker);
  const bool bar = writer && !o.quiet && ::isatty(STDERR_FILENO);
  auto last_draw = std::chrono::steady_clock::now();
  // a finished run of this rank, in run order; "" when a run failed
  auto take_local = [&](std::int64_t run) {
    std::unique_lock lock(m);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done.count(run) || !failure.empty(); }))
      if (interrupted) return std::string();
    if (!done.count(run)) return std::string();
    std::string row = std::move(done[run]);
    done.erase(run);
    return row;
  };
#if VIPRO_HAVE_MPI
  if (ranks.mpi && !writer) {  // send every row of this rank to rank 0, in order
    for (std::int64_t p = 0;; ++p) {
      const std::int64_t run = owned(p);
      if (run >= plan.runs) break;
      const std::string row = take_local(run);
      if (row.empty()) {
        MPI_Send(failure.data(), static_cast<int>(failure.size()), MPI_CHAR, 0, tag_failure, MPI_COMM_WORLD);
        break;
      }
      MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, tag_row, MPI_COMM_WORLD);
    }
    for (auto& t : pool) t.join();
    return failure.empty() ? ok : failed;
  }
  std::vector<std::deque<std::string>> inbox(static_cast<std::size_t>(ranks.size));  // rows from each rank, in order
#endif
  auto take = [&](std::int64_t run) -> std::string {
#if VIPRO_HAVE_MPI
    const int from = owner(run);
    if (ranks.mpi && from != 0) {
      auto& q = inbox[static_cast<std::size_t>(from)];
      while (q.empty()) {  // rows of one rank arrive in its run order; keep others' for later
        MPI_Status st;
        MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
        int n = 0;
        MPI_Get_count(&st, MPI_CHAR, &n);
        std::string msg(static_cast<std::size_t>(n), '\0');
        MPI_Recv(msg.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (st.MPI_TAG == tag_failure) {
          std::lock_guard lock(m);
          failure = "rank " + std::to_string(st.MPI_SOURCE) + ", " + msg;
          return std::string();
        }
        inbox[static_cast<std::size_t>(st.MPI_SOURCE)].push_back(std::move(msg));
      }
      std::string row = std::move(q.front());
      q.pop_front();
      return row;
    }
#endif
    (void)owner;
    return take_local(run);
  };
  std::int64_t written = start;
  while (written < plan.runs) {
    const std::string row = take(written);
    if (row.empty()) break;
    if (std::fputs(row.c_str(), f) < 0 || std::fflush(f) != 0)
      throw io::OutputError(partial.string() + ": write failed: " + std::strerror(errno));
    ++written;
    if (bar && std::chrono::steady_clock::now() - last_draw > std::chrono::milliseconds(100)) {
      last_draw = std::chrono::steady_clock::now();
      std::fprintf(stderr, "\r%lld / %lld runs", static_cast<long long>(written), static_cast<long long>(plan.runs));
    }
  }
  stop = !failure.empty() || stop;
  for (auto& t : pool) t.join();
  if (bar) std::fprintf(stderr, "\r%*s\r", 40, "");
  if (f && std::fclose(f) != 0) throw io::OutputError(partial.string() + ": write failed: " + std::strerror(errno));
  if (!failure.empty()) {
    std::fprintf(stderr, "%s\n", failure.c_str());
#if VIPRO_HAVE_MPI
    if (ranks.mpi) MPI_Abort(MPI_COMM_WORLD, failed);
#endif
    return failed;
  }
  if (interrupted && written < plan.runs) {
    std::fprintf(stderr, "interrupted: %lld of %lld runs are in %s; --resume continues\n",
                 static_cast<long long>(written), static_cast<long long>(plan.runs), partial.c_str());
    return interrupted_exit;
  }
  if (fs::exists(partial)) fs::rename(partial, out);

  const std::string summary = summarise(out, plan);
  fs::path summary_path = out;
  summary_path.replace_extension(".summary.csv");
  io::write_file(summary_path, summary);
  if (!o.quiet) {
    std::printf("%lld runs (%lld run now) x %d threads x %d processes -> %s\n", static_cast<long long>(plan.runs),
                static_cast<long long>(plan.runs - start), jobs, ranks.size, out.c_str());
    std::printf("%s", summary.c_str());
  }
  return ok;
}

}  // namespace

int sweep_command(const SweepOptions& o) {
  MpiSession session;
  if (session.ranks.rank == 0) return sweep_on(o, session.ranks);
  // other ranks: the same validation, but only rank 0 speaks
  try {
    return sweep_on(o, session.ranks);
  } catch (const InputError&) {
    return bad_input;
  } catch (const std::exception&) {
    return failed;
  }
}

}  // namespace vipro::app
