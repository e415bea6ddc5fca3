// vipro: the command line (README.md, "Command line"). Parses arguments, loads and validates everything, and
// only then opens output files. Exit codes: 0 success; 1 an expectation failed or the run failed;
// 2 bad input (arguments or scene), in which case nothing is written.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <string_view>
#include <utility>
#include <new>

#include "commands.hpp"
#include "launcher.hpp"
#include "signals.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/core/link_network.hpp"
#include "vipro/io/files.hpp"
#include "vipro/scene/printable.hpp"
#include "vipro/version.hpp"

namespace {

using namespace vipro::app;

// `vipro run`: its options into `run`
CLI::App* add_run(CLI::App& cli, RunOptions& run) {
  CLI::App* run_cmd = cli.add_subcommand("run", "Run one scene (default: the paper's ring of 6, d = 50, adaptive gain)");
  run_cmd->add_option("scene", run.scene, "Scene file (TOML)");
  run_cmd->add_option("--out", run.out, "Output folder (default: renders/<name>)");
  run_cmd->add_option("--set", run.overrides, "Override a scene key, e.g. --set network.delay=70")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  run_cmd->add_flag("--no-render", run.no_render, "Write no frames, video or figures");
  run_cmd->add_flag("--quiet,-q", run.quiet, "Print nothing but errors");
  return run_cmd;
}

// `vipro check`: its options into `check`
CLI::App* add_check(CLI::App& cli, CheckOptions& check) {
  CLI::App* check_cmd = cli.add_subcommand("check", "Run scenes and compare their [expect] sections");
  check_cmd->add_option("paths", check.paths, "Scene files or folders")->required();
  check_cmd->add_option("--set", check.overrides, "Override a key in every scene")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  check_cmd->add_option("--format", check.formats, "With --figures: png, svg or pdf (repeat for several; default png and svg)")
      ->allow_extra_args(false);
  check_cmd->add_option("--figures", check.figures, "Write DIR/check.png and .svg: every run's states, side by side")
      ->type_name("DIR");
  check_cmd->add_flag("--quiet,-q", check.quiet, "Print only the closing line and failures");
  return check_cmd;
}

// `vipro analyze`: its options into `analyze`
CLI::App* add_analyze(CLI::App& cli, AnalyzeOptions& analyze) {
  CLI::App* analyze_cmd = cli.add_subcommand("analyze", "Spectral analysis: ρ, predicted steps, best constant gain, stability map");
  analyze_cmd->add_option("scene", analyze.scene, "Scene file (TOML); default: the built-in scene");
  analyze_cmd->add_option("--set", analyze.overrides, "Override a scene key")->type_name("KEY=VALUE")->allow_extra_args(false);
  analyze_cmd->add_option("--map", analyze.maps, "Stability map axes: gain=LO:HI:N and delay=LO:HI:N")
      ->type_name("AXIS=LO:HI:N")
      ->allow_extra_args(false);
  analyze_cmd->add_option("--out", analyze.out, "Folder for stability.csv and stability.png (default renders/<name>)");
  analyze_cmd->add_option("--ranks", analyze.ranks,
                          "Report the memory each of R MPI ranks needs for the run split over them (1: one process; "
                          "docs/distributed.md)")
      ->type_name("R")
      ->check(CLI::Range(1, 1000000));
  analyze_cmd->add_flag("--json", analyze.json, "Print JSON instead of text");
  return analyze_cmd;
}

// `vipro sweep`: its options into `sweep`
CLI::App* add_sweep(CLI::App& cli, SweepOptions& sweep) {
  CLI::App* sweep_cmd = cli.add_subcommand("sweep", "Run the Cartesian product of --vary values on all cores, one CSV row per run");
  sweep_cmd->add_option("scene", sweep.scene, "Scene file (TOML); default: the built-in scene");
  sweep_cmd->add_option("--vary", sweep.vary, "KEY=LIST: LO:HI (whole numbers), LO:HI:step=S, LO:HI:N (N values) or a,b,c")
      ->type_name("KEY=LIST")
      ->required()
      ->allow_extra_args(false);
  sweep_cmd->add_option("--set", sweep.overrides, "Override a key in every run")->type_name("KEY=VALUE")->allow_extra_args(false);
  sweep_cmd->add_option("--jobs,-j", sweep.jobs, "Threads (default: every core)")->check(CLI::Range(1, 4096));
  sweep_cmd->add_option("--out", sweep.out, "CSV file (default renders/<name>/sweep.csv)");
  sweep_cmd->add_flag("--resume", sweep.resume, "Continue a killed sweep from its .partial file");
  sweep_cmd->add_flag("--with-physics", sweep.with_physics, "Run the robots too (default: the consensus alone)");
  sweep_cmd->add_flag("--quiet,-q", sweep.quiet, "Print nothing but errors");
  return sweep_cmd;
}

// `vipro plot`: its options into `plot`
CLI::App* add_plot(CLI::App& cli, PlotOptions& plot) {
  CLI::App* cmd = cli.add_subcommand("plot", "Draw a sweep's CSV, or redraw a run's figures from its files");
  cmd->add_option("source", plot.source, "A sweep's CSV (or its .summary.csv), or a run's output folder")->required();
  cmd->add_option("--x", plot.x, "Sweep: the varied key along x (a column of the CSV)");
  cmd->add_option("--y", plot.y, "Sweep: the column to plot (first_hit, settled, converged, final_disagreement, ...)");
  cmd->add_option("--group", plot.group, "Sweep: one line per value of this column");
  cmd->add_flag("--log-x", plot.log_x, "Sweep: a log scale along x");
  cmd->add_flag("--log-y", plot.log_y, "Sweep: a log scale along y");
  cmd->add_option("--format", plot.formats, "png, svg or pdf (repeat for several; default png and svg)")->allow_extra_args(false);
  cmd->add_option("--size", plot.size, "WIDTH HEIGHT in inches (default 6 3.5)")->expected(2);
  cmd->add_option("--dpi", plot.dpi, "The PNG's pixels per inch (default 200)");
  cmd->add_option("--out", plot.out, "Sweep: the figure's path without extension (default beside the CSV); run: a folder");
  cmd->add_option("--scene", plot.scene, "Run: the scene file for what the files lack (default: the one metrics.json names)");
  cmd->add_option("--figure", plot.figures, "Run: only these figures (states, xy, disagreement, gain, connectivity, paths, tracking)")
      ->allow_extra_args(false);
  cmd->add_flag("--quiet,-q", plot.quiet, "Print nothing but errors");
  return cmd;
}

}  // namespace

int main(int argc, char** argv) {
  install_signal_handlers();
  catch_stop_signals();  // from the first moment; check and analyze replace it with an immediate exit
  CLI::App cli{"vipro: a headless co-simulator for networked mobile robots.\n"
               "A consensus protocol with communication delays, its metrics, and scene files that\n"
               "carry their own expectations.",
               "vipro"};
  cli.set_version_flag("--version", std::string("vipro ") + vipro::version);
  cli.require_subcommand(1);
  cli.footer("Exit codes: 0 success, 1 an expectation or the run failed, 2 bad input.\n"
             "Scene keys: docs/scenes.md; outputs: docs/outputs.md.");

  RunOptions run;
  CheckOptions check;
  AnalyzeOptions analyze;
  SweepOptions sweep;
  PlotOptions plot;
  CLI::App* run_cmd = add_run(cli, run);
  CLI::App* check_cmd = add_check(cli, check);
  CLI::App* analyze_cmd = add_analyze(cli, analyze);
  CLI::App* sweep_cmd = add_sweep(cli, sweep);
  CLI::App* plot_cmd = add_plot(cli, plot);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "command line: %s\nRun 'vipro --help' for usage.\n", vipro::printable(e.what()).c_str());
    return bad_input;
  }

  for (const auto& [cmd, name] : {std::pair{check_cmd, "check"}, std::pair{analyze_cmd, "analyze"}, std::pair{plot_cmd, "plot"}})
    if (*cmd && launched_processes() > 1) {
      if (launched_rank() == 0)  // one message, not one per rank
        std::fprintf(stderr,
                     "vipro %s runs in one process, and was started as %lld MPI processes (mpirun -np, srun): "
                     "run it without the launcher%s\n",
                     name, static_cast<long long>(launched_processes()),
                     std::string_view(name) == "analyze" ? " (--ranks R reports a run split over R ranks)" : "");
      return bad_input;
    }

  try {
    if (*run_cmd) return run_command(run);
    if (*check_cmd) return check_command(check);
    if (*analyze_cmd) return analyze_command(analyze);
    if (*sweep_cmd) return sweep_command(sweep);
    if (*plot_cmd) return plot_command(plot);
  } catch (const vipro::InputError& e) {
    std::fprintf(stderr, "%s\n", vipro::printable(e.what()).c_str());
    return bad_input;
  } catch (const vipro::io::OutputRefused& e) {  // before anything was written
    std::fprintf(stderr, "%s\n", vipro::printable(e.what()).c_str());
    return bad_input;
  } catch (const vipro::io::OutputError& e) {
    std::fprintf(stderr, "%s\n", vipro::printable(e.what()).c_str());
    return failed;
  } catch (const vipro::core::LinkLimit& e) {  // a disk's agents gathered beyond the memory limit
    std::fprintf(stderr, "vipro: %s\n", vipro::printable(e.what()).c_str());
    return failed;
  } catch (const vipro::Stopped&) {  // SIGINT or SIGTERM before any output (a scene loading, a sweep planned)
    std::fprintf(stderr, "interrupted: nothing was written\n");
    return interrupted_exit;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "vipro: out of memory (lower the scene's size, or memory_limit_gib if it let this through)\n");
    return failed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vipro: internal error: %s\n", vipro::printable(e.what()).c_str());
    return failed;
  }
  return bad_input;
}
