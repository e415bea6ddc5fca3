#pragma once
// Internal: the names a scene file uses for each choice, and the value each one stands for. A
// table maps names to values explicitly, so the order of an enum's members never decides what a
// name means.

#include <array>
#include <optional>
#include <span>
#include <string_view>

#include "reader.hpp"
#include "vipro/core/consensus.hpp"
#include "vipro/io/output_def.hpp"
#include "vipro/metrics/metrics.hpp"
#include "vipro/physics/physics_def.hpp"
#include "vipro/render/render_def.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::scene::detail {

template <class E>
struct Named {
  std::string_view name;
  E value;
};

// the value named by `key` in this section (InputError listing the names otherwise), or fallback
template <class E, std::size_t N>
E choose(Section& s, std::string_view key, E fallback, const std::array<Named<E>, N>& table) {
  std::array<std::string_view, N> names{};
  std::size_t fallback_index = 0;
  for (std::size_t i = 0; i < N; ++i) {
    names[i] = table[i].name;
    if (table[i].value == fallback) fallback_index = i;
  }
  return table[s.choice(key, fallback_index, names)].value;
}

// the value named by `key`, or nullopt when the section does not have the key
template <class E, std::size_t N>
std::optional<E> choose_optional(Section& s, std::string_view key, const std::array<Named<E>, N>& table) {
  if (!s.has(key)) return std::nullopt;
  return choose(s, key, table[0].value, table);
}

inline constexpr std::array<Named<metrics::Verdict>, 6> verdicts{{{"settled", metrics::Verdict::settled},
                                                                 {"oscillating", metrics::Verdict::oscillating},
                                                                 {"contracting", metrics::Verdict::contracting},
                                                                 {"stalled", metrics::Verdict::stalled},
                                                                 {"unstable", metrics::Verdict::unstable},
                                                                 {"diverged", metrics::Verdict::diverged}}};
// "stuck at the end" is what metrics.json says; "stuck", its name before, still reads
inline constexpr std::array<Named<metrics::PhysicalVerdict>, 4> physical_verdicts{
    {{"settled", metrics::PhysicalVerdict::settled},
     {"not at target", metrics::PhysicalVerdict::not_at_target},
     {"stuck at the end", metrics::PhysicalVerdict::stuck},
     {"stuck", metrics::PhysicalVerdict::stuck}}};
inline constexpr std::array<Named<core::Topology>, 8> topologies{{{"ring", core::Topology::ring},
                                                                 {"path", core::Topology::path},
                                                                 {"star", core::Topology::star},
                                                                 {"complete", core::Topology::complete},
                                                                 {"grid", core::Topology::grid},
                                                                 {"random", core::Topology::random},
                                                                 {"custom", core::Topology::custom},
                                                                 {"disk", core::Topology::disk}}};
inline constexpr std::array<Named<core::UpdateRule>, 2> update_rules{
    {{"neighbor", core::UpdateRule::neighbor}, {"full", core::UpdateRule::full}}};
inline constexpr std::array<Named<core::GainMode>, 4> gain_modes{{{"constant", core::GainMode::constant},
                                                                 {"adaptive", core::GainMode::adaptive},
                                                                 {"local", core::GainMode::local},
                                                                 {"age", core::GainMode::age}}};
inline constexpr std::array<Named<metrics::Reference>, 3> references{{{"mean", metrics::Reference::mean},
                                                                     {"spread", metrics::Reference::spread},
                                                                     {"absolute", metrics::Reference::absolute}}};
inline constexpr std::array<Named<io::GraphFormat>, 2> graph_formats{
    {{"csv", io::GraphFormat::csv}, {"graphml", io::GraphFormat::graphml}}};
inline constexpr std::array<Named<physics::Coupling>, 2> couplings{
    {{"reference", physics::Coupling::reference}, {"feedback", physics::Coupling::feedback}}};
inline constexpr std::array<Named<physics::Mapping>, 2> mappings{
    {{"lanes", physics::Mapping::lanes}, {"plane", physics::Mapping::plane}}};
inline constexpr std::array<Named<physics::Shape>, 2> shapes{{{"box", physics::Shape::box}, {"disc", physics::Shape::disc}}};
inline constexpr std::array<Named<physics::Formation>, 4> formations{{{"none", physics::Formation::none},
                                                                     {"circle", physics::Formation::circle},
                                                                     {"grid", physics::Formation::grid},
                                                                     {"custom", physics::Formation::custom}}};
inline constexpr std::array<Named<physics::ControllerKind>, 2> controllers{
    {{"direct", physics::ControllerKind::direct}, {"navigate", physics::ControllerKind::navigate}}};
inline constexpr std::array<Named<physics::Assignment>, 2> assignments{
    {{"fixed", physics::Assignment::fixed}, {"optimal", physics::Assignment::optimal}}};
inline constexpr std::array<Named<physics::StartRule>, 2> start_rules{
    {{"drawn", physics::StartRule::drawn}, {"free", physics::StartRule::free}}};
inline constexpr std::array<Named<core::Jitter>, 3> jitters{
    {{"none", core::Jitter::none}, {"uniform", core::Jitter::uniform}, {"geometric", core::Jitter::geometric}}};
inline constexpr std::array<Named<core::Delivery>, 2> deliveries{
    {{"latest", core::Delivery::latest}, {"fifo", core::Delivery::fifo}}};
inline constexpr std::array<Named<Partition>, 2> partitions{
    {{"index", Partition::index}, {"rcm", Partition::rcm}}};
// [network] loss_model: the Bernoulli rate is `loss`; "none" is not a name (no loss is loss = 0)
inline constexpr std::array<Named<core::LossModel>, 2> loss_models{
    {{"bernoulli", core::LossModel::bernoulli}, {"gilbert-elliott", core::LossModel::gilbert_elliott}}};
inline constexpr std::array<Named<render::Antialiasing>, 3> antialiasing_modes{
    {{"shader", render::Antialiasing::shader}, {"msaa", render::Antialiasing::msaa}, {"none", render::Antialiasing::none}}};
inline constexpr std::array<Named<figure::Format>, 3> figure_formats{
    {{"png", figure::Format::png}, {"svg", figure::Format::svg}, {"pdf", figure::Format::pdf}}};
// x264's presets, passed to ffmpeg as written
inline constexpr std::array<Named<std::string_view>, 9> video_presets{
    {{"ultrafast", "ultrafast"}, {"superfast", "superfast"}, {"veryfast", "veryfast"}, {"faster", "faster"}, {"fast", "fast"},
     {"medium", "medium"}, {"slow", "slow"}, {"slower", "slower"}, {"veryslow", "veryslow"}}};
// the top-level sections of a scene file
inline constexpr std::array<std::string_view, 11> section_names{
    "network", "initial", "gain", "protocol", "convergence", "expect", "physics", "robots", "sensing", "render", "output"};

}  // namespace vipro::scene::detail
