#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "render_output.hpp"
#include "vipro/figure/run_figures.hpp"
#include "signals.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/sim/simulation.hpp"
#include "sweep/ranks.hpp"
#if VIPRO_HAVE_MPI
#include "vipro/distributed/run.hpp"
#include "split_rank.hpp"
#include "verdict_detail.hpp"
#endif

#include "vipro/scene/printable.hpp"

namespace vipro::app {

namespace fs = std::filesystem;

namespace {

// SIGINT / SIGTERM during a run (signals.hpp): the step in progress finishes, then the run
// unwinds, so every output still being written is removed (its temporary file) and the complete
// ones stay.
struct Interrupted {
  std::int64_t step;
};

class InterruptWatch final : public sim::StepObserver {
 public:
  void on_step(const sim::StepView& v) override {
    if (interrupted()) throw Interrupted{v.consensus.step()};
  }
};

// A progress bar on stderr for long runs on a terminal. Wall-clock time only paces the display;
// the simulation never sees it.
class ProgressBar final : public sim::StepObserver {
 public:
  explicit ProgressBar(std::int64_t steps) : steps_(steps), start_(clock::now()), last_(start_) {}

  void on_step(const sim::StepView& v) override {
    const core::ConsensusState& s = v.consensus;
    if ((s.step() & 255) != 0) return;
    const auto now = clock::now();
    if (now - last_ < std::chrono::milliseconds(100) || now - start_ < std::chrono::milliseconds(500))
      return;
    last_ = now;
    draw(s.step());
  }
  void on_finish(const metrics::Summary&) override {
    if (last_ != start_) std::fprintf(stderr, "\r%*s\r", 72, "");
  }

 private:
  using clock = std::chrono::steady_clock;
  void draw(std::int64_t k) const {
    const int width = 40;
    const double f = static_cast<double>(k) / static_cast<double>(steps_);
    const int filled = static_cast<int>(f * width);
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%  step %lld/%lld", filled,
                 "########################################", width - filled, "",
                 static_cast<int>(f * 100.0), static_cast<long long>(k),
                 static_cast<long long>(steps_));
    std::fflush(stderr);
  }
  std::int64_t steps_;
  clock::time_point start_, last_;
};

std::string robot_list(const std::vector<std::int32_t>& robots, const std::vector<double>& distance) {
  std::string out;
  char buf[64];
  for (std::size_t q = 0; q < robots.size() && q < 12; ++q) {
    const auto i = static_cast<std::size_t>(robots[q]);
    std::snprintf(buf, sizeof buf, "%s%d (%.3g m)", q ? ", " : "", robots[q], distance[i]);
    out += buf;
  }
  if (robots.size() > 12) out += ", … " + std::to_string(robots.size()) + " in all";
  return out;
}

// how many times robots got stuck over the run, when that differs from how many are stuck at its end
std::string stuck_episodes_note(const metrics::PhysicalSummary& p) {
  if (p.stuck_episodes == 0 || p.stuck_episodes == static_cast<std::int64_t>(p.stuck.size())) return "";
  return "; " + std::to_string(p.stuck_episodes) + " stuck episode" + (p.stuck_episodes == 1 ? "" : "s") +
         " over the run";
}

std::string physical_verdict_line(const metrics::PhysicalSummary& p, metrics::RunEnd end) {
  char buf[160];
  if (end != metrics::RunEnd::completed && p.verdict == metrics::PhysicalVerdict::not_at_target)
    return "physical verdict: NOT AT TARGET: the run ended early; the robots stand where it left them" +
           stuck_episodes_note(p);
  switch (p.verdict) {
    case metrics::PhysicalVerdict::settled:
      std::snprintf(buf, sizeof buf, "physical verdict: settled (every robot within %.3g m of its target)", p.at_target);
      return buf + stuck_episodes_note(p);
    case metrics::PhysicalVerdict::not_at_target:
      return "physical verdict: NOT AT TARGET: robots " + robot_list(p.not_at_target, p.final_distance) +
             stuck_episodes_note(p);
    case metrics::PhysicalVerdict::stuck:
      std::snprintf(buf, sizeof buf, " (no closer to a fixed target for the last %.3g s)", p.stuck_time);
      return "physical verdict: STUCK AT THE END: robots " + robot_list(p.stuck, p.final_distance) + buf +
             (p.not_at_target.size() > p.stuck.size()
                  ? "; not at target: " + std::to_string(p.not_at_target.size()) + " robots"
                  : std::string()) +
             stuck_episodes_note(p);
  }
  return "";
}

void print_summary(const scene::Model& m, const metrics::Summary& s,
                   const std::vector<metrics::Check>& checks) {
  std::printf("%s: %s, %s gain, %lld steps\n", m.name.c_str(), describe_network(m).c_str(),
              describe_gain(m).c_str(), static_cast<long long>(s.steps));
  const char* ref = s.reference == metrics::Reference::mean     ? "|mean x(0)|"
                    : s.reference == metrics::Reference::spread ? "the initial spread"
                                                                : "1 (absolute)";
  std::printf("  threshold   %.6g (tolerance %g of %s)\n", s.threshold, s.tolerance, ref);
  std::printf("  first-hit   %s\n", s.convergence_step
                                        ? ("step " + std::to_string(*s.convergence_step)).c_str()
                                        : "none within the run");
  std::printf("  settled     %s\n", s.settling_step
                                        ? ("step " + std::to_string(*s.settling_step)).c_str()
                                        : "no (δ is above the threshold at the last step)");
  std::printf("  verdict     %s%s\n", std::string(metrics::to_string(s.verdict)).c_str(),
              verdict_detail(s).c_str());
  if (s.diverged) {
    std::printf("  DIVERGED    the state stopped being finite at step %lld; states are recorded up "
                "to step %lld\n",
                static_cast<long long>(*s.divergence_step), static_cast<long long>(s.steps_run));
  } else {
    if (s.end == metrics::RunEnd::stopped)
      std::printf("  STOPPED     at step %lld of %lld\n", static_cast<long long>(s.steps_run),
                  static_cast<long long>(s.steps));
    std::printf("  final δ     %.6g\n", s.final_disagreement);
    if (s.dimensions == 1)
      std::printf("  consensus   %.17g (initial mean %.17g, drift %.3g)\n", s.consensus_value[0],
                  s.initial_mean[0], s.drift);
    else  // each coordinate's value beside its own mean and drift
      for (std::size_t c = 0; c < s.consensus_value.size(); ++c)
        std::printf("  consensus %c %.17g (initial mean %.17g, drift %.3g)\n", c == 0 ? 'x' : 'y', s.consensus_value[c],
                    s.initial_mean[c], s.coordinate_drift[c]);
  }
  if (s.physics) {
    const metrics::PhysicalSummary& p = *s.physics;
    // robots that all drive to [[robot]] goals follow no consensus, whatever physics.coupling says;
    // nor do their positions agree, so the spread's first-hit and settling say nothing of them:
    // their verdict (next line) is whether each reached its last goal
    const bool coupled = !m.robots.all_have_goals(m.consensus.agents());
    if (coupled)
      std::printf("  robots      %s coupling, %.4g s of robot time; physical first-hit %s, settled %s "
                  "(threshold %.4g)\n",
                  physics::coupling_name(m.physics.coupling, m.robots, m.consensus.agents()), p.robot_time,
                  metrics::format_step(p.convergence_step).c_str(), metrics::format_step(p.settling_step).c_str(),
                  p.threshold);
    else
      std::printf("  robots      driving to their goals, not coupled, %.4g s of robot time\n", p.robot_time);
    std::printf("              %s\n", physical_verdict_line(p, s.end).c_str());
    std::printf("              tracking error rms %.4g m, max %.4g m; collisions %lld robot, %lld wall; "
                "largest wheel force %.3g N\n",
                p.tracking_rms, p.tracking_max, static_cast<long long>(p.robot_contacts),
                static_cast<long long>(p.wall_contacts), p.max_wheel_force);
  }
  if (s.network)
    std::printf("  network     %lld messages, %lld lost (%.4g); age of the values used: mean %.3g, max %lld steps\n",
                static_cast<long long>(s.network->messages), static_cast<long long>(s.network->lost),
                s.network->loss_rate, s.network->mean_age, static_cast<long long>(s.network->max_age));
  if (s.network && s.network->radio_blocked)
    std::printf("              the radio stopped %lld of them\n", static_cast<long long>(*s.network->radio_blocked));
  if (s.network && s.network->connectivity) {
    const auto& c = *s.network->connectivity;
    char lambda2[64] = "λ₂ not computed (too many agents)";
    if (c.min_lambda2) std::snprintf(lambda2, sizeof lambda2, "min λ₂ %.4g", *c.min_lambda2);
    if (c.lambda2_unresolved > 0)
      std::snprintf(lambda2, sizeof lambda2, "λ₂ not resolved %lld times", static_cast<long long>(c.lambda2_unresolved));
    const std::string measured = c.every > 1 ? " measured (every " + std::to_string(c.every) + ")" : "";
    std::printf("              connected at %.4g %% of the steps%s%s; %s; at most %d component%s\n",
                100.0 * c.connected_fraction, measured.c_str(),
                c.first_disconnection ? (", first split at step " + std::to_string(*c.first_disconnection)).c_str() : "",
                lambda2, c.max_components, c.max_components == 1 ? "" : "s");
  }
  if (s.trigger) {
    const metrics::TriggerSummary& t = *s.trigger;
    if (t.saved_until_settled)  // first: what events saved while there was something to agree on
      std::printf("  trigger     %.1f %% of the messages saved up to settling (%lld sent by step %lld, against "
                  "sending every step)\n",
                  100.0 * *t.saved_until_settled, static_cast<long long>(*t.messages_until_settled),
                  static_cast<long long>(*s.settling_step));
    else
      std::printf("  trigger     not settled: no saving up to settling\n");
    std::printf("              over the whole run %lld broadcasts, %lld messages of %lld periodic ones (%.1f %% "
                "saved); an agent every %.3g steps on average, at most %lld\n",
                static_cast<long long>(t.broadcasts), static_cast<long long>(t.messages),
                static_cast<long long>(t.periodic_messages), 100.0 * t.saved_fraction, t.mean_interval,
                static_cast<long long>(t.max_interval));
  }
  if (s.leader)
    std::printf("  leader      agent %d on its reference; tracking error within τ %s, mean over the last 10 %% "
                "%.4g, largest %.4g\n",
                s.leader->agent,
                s.leader->first_within ? ("at step " + std::to_string(*s.leader->first_within)).c_str() : "never",
                s.leader->final_mean_error, s.leader->max_error);
  for (const metrics::Check& c : checks)
    if (c.checked)
      std::printf("  expect      %-28s %-26s %s\n", c.expected.c_str(), c.actual.c_str(), c.pass ? "pass" : "FAIL");
    else  // neither pass nor FAIL: its actual, "not checked (physics off)", says it once
      std::printf("  expect      %-28s %s\n", c.expected.c_str(), c.actual.c_str());
}

// everything a run may leave in its output folder (each figure in each format); a folder that
// holds anything else is refused
const std::vector<std::string_view>& run_outputs() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"states.csv",    "robots.csv",   "messages.csv", "network.csv", "graph.csv",
                                  "graph.graphml", "metrics.json", "frames",       "video.mp4",   ".ffmpeg.log"};
    for (figure::Kind k : figure::all_kinds)
      for (figure::Format f : {figure::Format::png, figure::Format::svg, figure::Format::pdf})
        n.push_back(std::string(figure::name(k)) + "." + figure::extension(f));
    return n;
  }();
  static const std::vector<std::string_view> views(names.begin(), names.end());
  return views;
}

}  // namespace

scene::Model load_run_model(const RunOptions& o) {
  std::vector<std::string> sets = o.overrides;
  if (o.no_render) sets.emplace_back("render.enabled=false");  // so the model (and its estimates) agree
  scene::Model model = o.scene.empty() ? scene::load_default(sets) : scene::load_file(o.scene, sets);
  model.overrides = o.overrides;  // what the user set: --no-render changes no number
  return model;
}

int run_command(const RunOptions& o) {
  // MPI_Init when mpirun or srun launched us: more than one rank splits the run
  const sweep::MpiSession session;
#if VIPRO_HAVE_MPI
  if (session.ranks().mpi) return split_run(o, session.ranks());
#endif
  // setup: everything that can be wrong with the input is found before any file is touched
  const scene::Model model = load_run_model(o);
  const fs::path dir = o.out.empty() ? fs::path("renders") / model.name : fs::path(o.out);
  return write_run(model, {.dir = dir, .render = !o.no_render, .quiet = o.quiet}).exit_code;
}

RunOutcome write_run(const scene::Model& whole, const RunTarget& target, std::span<sim::StepObserver* const> extra) {
  const scene::Model& model = whole;  // until the run: a split run's rank drops it while it steps
  const fs::path& dir = target.dir;
  RunOptions o;
  o.no_render = !target.render;
  o.quiet = target.quiet;
  RunOutcome outcome;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))  // before the GL context (a link: OutputFolder says so)
    throw io::OutputRefused(dir.string() + ": exists and is not a folder; vipro replaces only a folder it wrote");
  if (!o.quiet) {
    for (const std::string& w : model.warnings) std::fprintf(stderr, "warning: %s\n", printable(w).c_str());
  }

  // the GL context before any file: a machine that cannot render fails before writing
  std::unique_ptr<RenderOutput> render;
  if (model.render.enabled && !o.no_render) try {
      render = std::make_unique<RenderOutput>(model, describe_caption(model));
    } catch (const render::FontError& e) {  // at the scene's key: the font is the input
      throw InputError(model.render.font_file, model.render.font_line, model.render.font_column,
                       std::string("render.font: ") + e.what());
    }

  // run: every output goes into a staging folder, swapped into place whole when the run is done
  io::OutputFolder folder(dir, run_outputs());
  const fs::path& staging = folder.staging();
  // the renderer's threads (frame writers, the encoder) stop before the folder goes: otherwise an
  // interrupted run's last frames land in a staging folder already removed, and stay there
  struct StopRender {
    std::unique_ptr<RenderOutput>& render;
    ~StopRender() { render.reset(); }
  } stop_render{render};
  try {
    std::vector<sim::StepObserver*> observers;
    std::unique_ptr<io::StatesWriter> states;
    if (model.output.states) {
      states = std::make_unique<io::StatesWriter>(staging / "states.csv", model);
      observers.push_back(states.get());
    }
    std::unique_ptr<io::MessagesWriter> messages;
    if (model.output.messages && model.consensus.def().network.active()) {
      messages = std::make_unique<io::MessagesWriter>(staging / "messages.csv", model.consensus.def().network.radio.on);
      observers.push_back(messages.get());
    }
    std::unique_ptr<io::NetworkWriter> network;
    const core::NetworkDef& links = model.consensus.def().network;
    if (model.output.network && (links.radio.on || links.link_timeout >= 0)) {
      network = std::make_unique<io::NetworkWriter>(staging / "network.csv", model);
      observers.push_back(network.get());
    }
    std::unique_ptr<io::RobotsWriter> robots;
    if (model.physics.enabled && model.output.robots) {
      robots = std::make_unique<io::RobotsWriter>(staging / "robots.csv", model);
      observers.push_back(robots.get());
    }
    if (render) render->attach(staging, observers);
    std::unique_ptr<ProgressBar> bar;
    const double work = static_cast<double>(model.steps) * model.consensus.agents() *
                        (model.physics.enabled ? 200.0 : 1.0);  // a robot costs ~200 agent-updates
    if (!o.quiet && ::isatty(STDERR_FILENO) && work > 5e7) {
      bar = std::make_unique<ProgressBar>(model.steps);
      observers.push_back(bar.get());
    }
    InterruptWatch watch;
    observers.insert(observers.begin(), &watch);  // first: nothing is written for a step it stops
    observers.insert(observers.begin() + 1, extra.begin(), extra.end());  // the caller's: may stop it too
    metrics::Summary& summary = outcome.summary;
    const std::int64_t steps = model.steps;
    try {
#if VIPRO_HAVE_MPI
      if (target.split) {  // messages.csv, robots.csv and the renderer are refused under R > 1
        distributed::start_all(ok);
        summary = target.split->run(states.get(), network.get());
        if (states) states->on_finish(summary);  // commits states.csv and network.csv, as sim::run's finish does
        if (network) network->on_finish(summary);
      } else {
        summary = sim::run(model, observers);
      }
#else
      summary = sim::run(model, observers);
#endif
    }
#if VIPRO_HAVE_MPI
    catch (const distributed::Interrupted& i) {  // the whole model is gone here: steps as it had them
      std::fprintf(stderr, "interrupted at step %lld of %lld: this run's outputs were removed, %s is as it was\n",
                   static_cast<long long>(i.step), static_cast<long long>(steps), dir.c_str());
      outcome.exit_code = interrupted_exit;
      return outcome;
    }
#endif
    catch (const Interrupted& i) {
      std::fprintf(stderr, "interrupted at step %lld of %lld: this run's outputs were removed, %s is as it was\n",
                   static_cast<long long>(i.step), static_cast<long long>(steps), dir.c_str());
      outcome.exit_code = interrupted_exit;
      return outcome;
    }
#if VIPRO_HAVE_MPI
    // a split run's rank loaded the whole model again after the run (it held only its block)
    const scene::Model& shown = target.split ? target.split->model() : whole;
#else
    const scene::Model& shown = whole;
#endif
    const metrics::Judgement judgement = metrics::judge(shown.expect, summary);
    const std::vector<metrics::Check>& checks = judgement.checks;
    io::write_file(staging / "metrics.json", io::metrics_json(shown, summary, checks));
    const bool graph = io::graph_csv_wanted(shown);
    const bool graphml = shown.output.graph_format == io::GraphFormat::graphml;
    const char* graph_file = graphml ? "graph.graphml" : "graph.csv";
    if (graph) io::write_file(staging / graph_file, graphml ? io::graph_graphml(shown) : io::graph_csv(shown));
    std::string render_note;
    const auto rendered = render ? render->finish(staging, render_note) : RenderOutput::Status::complete;
    const bool render_failed = rendered != RenderOutput::Status::complete;
#if VIPRO_HAVE_MPI
    // a split run: a stop flag raised on any rank since the last row counts as rank 0's own
    if (target.split && target.split->agree_outputs([] { return stop::requested() ? interrupted_exit : ok; }) != ok) throw Stopped();
#endif
    stop::throw_if_requested();  // the last moment a signal can leave dir as it was: then one rename
    fs::path kept = dir;
    if (rendered == RenderOutput::Status::incomplete) {  // the earlier outputs stay; this run's beside them
      kept = folder.keep_incomplete();
      render_note += "\nthis run's outputs are incomplete: they are in " + kept.string() + "; " + dir.string() +
                     " is as it was";
    } else {
      folder.commit();  // complete, or complete but for a video there was no ffmpeg to make
    }

    const bool failed_unexpectedly = judgement.failed_unexpectedly;
    if (!o.quiet) {
      print_summary(shown, summary, checks);
      std::string files;
      if (states) files += "states.csv, ";
      if (robots) files += "robots.csv, ";
      if (messages) files += "messages.csv, ";
      if (network) files += "network.csv, ";
      files += graph ? std::string(graph_file) + ", metrics.json" : "metrics.json";
      if (render) files += render->written();
      std::printf("  wrote       %s in %s\n", files.c_str(), kept.c_str());
      if (!graph && shown.output.graph == io::GraphOutput::automatic)
        std::printf("              %s skipped (%s; output.graph = true writes it)\n", graph_file,
                    shown.consensus.def().network.radio.on
                        ? "the radio decides the links"
                        : (std::to_string(shown.consensus.graph().edge_count()) + " links of a generated graph").c_str());
    }
    if (failed_unexpectedly && summary.diverged)
      std::fprintf(stderr, "%s: the run diverged at step %lld (the state stopped being finite)\n",
                   shown.source.c_str(), static_cast<long long>(*summary.divergence_step));
    else if (failed_unexpectedly)
      std::fprintf(stderr,
                   "%s: the run is unstable%s (expect it with [expect] verdict = \"unstable\")\n",
                   shown.source.c_str(), verdict_detail(summary).c_str());
    for (std::size_t at; (at = render_note.find(staging.string())) != std::string::npos;)
      render_note.replace(at, staging.string().size(), kept.string());  // where its files are now
    // --quiet prints nothing but errors: a run that fails says why (its [expect], its frames) all the same
    if (o.quiet && !judgement.pass && !failed_unexpectedly)
      std::fprintf(stderr, "%s: [expect] not met: %s\n", shown.source.c_str(), describe_failures(checks).c_str());
    if (!render_note.empty() && (!o.quiet || render_failed)) std::fprintf(stderr, "%s\n", render_note.c_str());
    outcome.render_note = render_note;
    outcome.kept = kept;
    outcome.exit_code = judgement.pass && !render_failed ? ok : failed;
    return outcome;
  } catch (const Stopped&) {  // after the last step: while the video, the figures or the files were written
#if VIPRO_HAVE_MPI
    if (target.split) target.split->agree_outputs(interrupted_exit);  // the other ranks stop too (once only)
#endif
    std::fprintf(stderr, "interrupted after the last step, while the outputs were written: this run's outputs were "
                 "removed, %s is as it was\n", dir.c_str());
    outcome.exit_code = interrupted_exit;
    return outcome;
  } catch (const io::OutputError& e) {  // a write failed: name the file where the user will look for it
    std::string message = e.what();
    const std::string hidden = staging.string(), shown = dir.string();
    for (std::size_t at; (at = message.find(hidden)) != std::string::npos;) message.replace(at, hidden.size(), shown);
    if (dynamic_cast<const io::OutputRefused*>(&e)) throw io::OutputRefused(message);  // still bad input: exit 2
    throw io::OutputError(message + " (" + shown + " is as it was)");
  }
}

}  // namespace vipro::app
