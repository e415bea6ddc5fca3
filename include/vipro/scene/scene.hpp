#pragma once
// Scene files (TOML; the keys: docs/scenes.md) -> an immutable Model. Nothing else in vipro reads TOML.
//
// Every section is parsed and validated here, including those of modules that come later, so a
// scene written today keeps working. An unknown key, a wrong type or a value out of range throws
// InputError naming file, line, column and key. `--set KEY=VALUE` overrides go through the same
// validation, their positions pointing into the argument.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "vipro/io/output_def.hpp"
#include "vipro/metrics/metrics.hpp"
#include "vipro/physics/physics_def.hpp"
#include "vipro/render/render_def.hpp"
#include "vipro/scene/error.hpp"

namespace vipro::scene {

// Documented limits of a scene (docs/scenes.md).
inline constexpr std::int64_t max_steps = 1'000'000'000;
inline constexpr std::int64_t max_agents = 100'000'000;
inline constexpr std::int64_t max_delay = 1'000'000;

// network.partition: the order a run split over MPI ranks cuts its agents into rank blocks in
// (docs/distributed.md); one process runs the same whichever it is
enum class Partition { index, rcm };

// where a key's value was given: its node in the scene file, or in a --set argument
struct KeyPlace {
  std::string file;
  std::int64_t line = 0, column = 0;
};

struct Model {
  std::string name;           // output folder name; default: the file's stem
  std::string source;         // the scene file, or "<default>"
  // the --set KEY=VALUE strings applied over the source, as given, in order: with the source they
  // make the model again (metrics.json's `overrides`)
  std::vector<std::string> overrides;
  std::uint32_t seed = 302;   // initial states (and the random graph unless network.graph_seed)
  std::int64_t steps = 2000;  // consensus steps K; 1..max_steps
  double memory_limit_gib = 16.0;  // refuse a run whose state would take more
  core::Consensus consensus;
  // how the graph was described, for summaries (the graph itself is in consensus)
  std::string topology_label;
  Partition partition = Partition::index;
  metrics::ConvergenceDef convergence;
  metrics::ExpectDef expect;
  physics::PhysicsDef physics;
  physics::RobotsDef robots;
  render::RenderDef render;
  io::OutputDef output;
  // how x(0) was given, so that a sweep can redraw it for another seed without parsing again
  bool initial_drawn = true;      // false: initial.values
  double initial_low = -5.0, initial_high = 5.0;
  bool graph_uses_seed = false;   // a random graph drawn from `seed` (no network.graph_seed)
  bool links_use_seed = false;    // per-link draws (loss, jitter, drawn delays, fading) from `seed` (no network.link_seed)
  // valid but questionable settings (a gain past the convexity bound, τ = 0); printed unless --quiet
  std::vector<std::string> warnings;
  // output_limit_gib against what a run's files would take (states.csv, robots.csv, network.csv,
  // messages.csv; frames/ when rendered): the error, at the `steps` key, that a run writing them
  // raises; none within the limit. Purpose::run throws the first at once.
  struct OutputRefusal {
    std::optional<InputError> rendered;    // the files and frames/ (render.enabled)
    std::optional<InputError> unrendered;  // the files alone (--no-render, vipro.run(render=False))
    const std::optional<InputError>& of(bool rendering) const { return rendering ? rendered : unrendered; }
  };
  OutputRefusal outputs_refused;
  // every key the loader asked for while reading this scene ("network.delay", "obstacle.center"),
  // sorted: what the documentation of the keys is checked against (tests/scene/test_keys.cpp)
  std::vector<std::string> keys_read;
  // a hash of every key read and the value it held (an override's or the file's), by value: the
  // same for texts that differ only in layout, comments, key order or how a number is written
  // (seed = 8, --set seed=0x8); what a split run's ranks compare (a scene's files: see the graph)
  std::uint64_t values_fingerprint = 0;
  // where each key read was given (a sub-table's keys one by one; a key at its default has none): what
  // a refusal made after loading points at (error_at)
  std::map<std::string, KeyPlace> key_places;
};

// An InputError at the first of `keys` the scene gave a value ("network.delay"), as the loader's
// errors are, file:line:column; at the scene file without a position when it gave none of them
InputError error_at(const Model& model, std::span<const std::string_view> keys, const std::string& message);

// What a scene is loaded for. A run writes states.csv and the rest, and output_limit_gib bounds
// them; `vipro analyze`, `vipro check`, `vipro sweep` and `vipro.load` write none of a run's files
// (a stability map, figures, a CSV row per run), so that limit is no reason to refuse the scene:
// loaded for no_files, a scene above it keeps its refusal in Model::outputs_refused, for a use that
// writes them after all (`vipro.run(scene, out=...)`). analysis is no_files for `vipro analyze`,
// which never runs the scene: its memory_limit_gib refuses only the graph and x(0) analyze holds,
// and a run beyond the limit is reported ("fits": false), not refused. Every other check is the
// same for all three.
enum class Purpose { run, no_files, analysis };

// overrides: `KEY=VALUE` strings from --set; VALUE is a TOML value, or a bare word taken as a string.
// ranks: the MPI ranks a split run runs over (docs/distributed.md); memory_limit_gib then holds
// per rank. purpose: what the model is loaded for (an analysis writes no run files)
Model load_file(const std::filesystem::path& path, const std::vector<std::string>& overrides = {},
                Purpose purpose = Purpose::run, int ranks = 1);
Model load_string(std::string_view toml_text, const std::string& source_name,
                  const std::vector<std::string>& overrides = {}, Purpose purpose = Purpose::run, int ranks = 1);
// The built-in default: the paper's ring of 6, d = 50, adaptive gain (every key at its default).
Model load_default(const std::vector<std::string>& overrides = {}, Purpose purpose = Purpose::run, int ranks = 1);

// What the memory budget (memory_limit_gib) counts for a model: one process (ranks 1), or each
// rank of a run split over `ranks` MPI ranks, which loads the whole graph and x(0) first and then
// holds its block (docs/distributed.md). ranks_needed: the fewest ranks within memory_limit_gib,
// 0 when no number of ranks is.
struct MemoryEstimate {
  int ranks = 1;
  double load_gib = 0.0, run_gib = 0.0, rank_gib = 0.0;  // rank_gib: the larger of the two
  int ranks_needed = 0;
};
MemoryEstimate memory_estimate(const Model& model, int ranks);

// The same scene with another seed: x(0) and the sensing noise redrawn, everything else shared.
// nullopt when the seed also draws the graph (topology = "random" without graph_seed) or the
// links (a per-link network without link_seed): load the scene again then.
std::optional<Model> reseed(const Model& model, std::uint32_t seed);

// Every *.toml under each path (a file or a folder, searched recursively), sorted.
std::vector<std::filesystem::path> collect_scene_files(std::span<const std::string> paths);

}  // namespace vipro::scene
