#pragma once
// The radio of [network.radio] (core::RadioDef): before each step's sends it decides from where the
// agents are which links carry the message, and it adds those positions to the message trace.
//
// Where the agents are: the robots' true poses when the physics runs (as they stand when the
// message goes out, before the period's motion), otherwise the points their states stand for
// (physics::TargetMap: the lanes, or origin + scale · x plus the formation slot in the plane).
// Shadowing is a counter-based normal draw of (seed, link, step): the same run whatever the order.
// With robots_block the other robots' chassis, where they stand at the send step, block the line
// of sight as obstacles do.
// With topology = "disk" there are no fixed links: each step the radio lists the pairs within range,
// found by a uniform grid of range-sized cells (never all pairs), and decides each of them.

#include <cstdint>
#include <span>
#include <vector>

#include "vipro/core/link_network.hpp"
#include "vipro/core/overwrite_buffer.hpp"
#include "vipro/physics/mapping.hpp"
#include "vipro/physics/obstacles.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::sim {

class Radio final : public core::LinkGate, public core::MessageObserver {
 public:
  // trace: where the placed messages go (null: no trace, and no positions are kept for it)
  Radio(const scene::Model& model, core::MessageObserver* trace);

  // with the physics: the robots' samples (their storage must stay put while the run lasts)
  void watch(std::span<const physics::RobotSample> robots) { robots_ = robots; }

  // topology "disk", split over MPI ranks (src/distributed/disk_run.hpp): list only the pairs
  // whose receiver is among `agents` (one rank's, ascending ids), and hear only the senders whose
  // mask entry is 1 (`present`, N entries, kept by the caller: the agents whose row this rank has
  // for the step; the others' rows are stale). Default: every receiver, every sender.
  void only_receivers(std::vector<std::int32_t> agents);
  void hear_only(const std::uint8_t* present) { present_ = present; }
  // where agent i stands at row k of `history` (the point its state stands for; not with robots)
  physics::Vec2 position(std::int32_t agent, const core::History& history, std::int64_t k) const;

  void carry(std::int64_t k, const core::History& history, std::span<std::uint8_t> carried) override;
  void reach(std::int64_t k, const core::History& history, std::vector<core::Reach>& pairs) override;
  void on_message(const core::MessageEvent& event) override;

 private:
  static double distance(physics::Vec2 a, physics::Vec2 b);
  // whether the message of step k on `link` gets from agent `from` to agent `to`, d apart
  bool carries(std::int32_t from, std::int32_t to, double d, std::uint64_t link, std::int64_t k) const;
  bool range_alone() const;
  void place_bodies();
  bool robot_between(std::int32_t from, std::int32_t to) const;
  void place(std::int64_t k, const core::History& history);

  const core::RadioDef& def_;
  const core::Graph& graph_;
  std::uint64_t seed_;
  physics::TargetMap map_;
  bool two_d_ = false;  // the state is 2-D (a second-order law's velocity rows follow the positions)
  std::vector<physics::Obstacle> obstacles_;
  std::vector<physics::Bounds> bounds_;
  physics::RobotsDef robots_def_;
  double reach_;                            // a chassis' half extent
  // squared distances surely within range / beyond it (range² less / more a hair far above the
  // rounding of both sides); only between them does the square root decide
  double range_inside_, range_outside_;
  std::span<const physics::RobotSample> robots_;
  // robots_block: every chassis where it stands at this send step, and the robots by x
  struct ByX {
    double x;
    std::int32_t robot;
  };
  std::vector<physics::Obstacle> bodies_;
  std::vector<ByX> by_x_;
  core::MessageObserver* trace_;
  std::vector<std::int32_t> receiver_;      // of each link                                      (E)
  std::vector<physics::Vec2> now_;          // every agent's position at this send step          (N)
  std::int64_t window_ = 1;                 // H + 1 send steps of positions kept for the trace
  std::vector<physics::Vec2> kept_;         // ring of now_ by send step                  ((H+1) x N)
  // topology "disk": the candidate pairs, every pair within range + skin_ of each other where the
  // agents stood at the last rebuild (anchor_). While no agent has moved skin_ / 2 since, every
  // pair within range is among them, and a step tests the candidates alone (a Verlet list).
  void rebuild_candidates();
  bool candidates_hold() const;
  std::vector<std::uint32_t> cell_first_, cell_fill_;  // the cells' agents: cell_agents_[first_[c] .. first_[c + 1])
  std::vector<std::int32_t> cell_agents_;
  std::vector<physics::Vec2> cell_placed_;             // their positions, in that order
  double skin_ = 0.0;                        // m
  std::vector<physics::Vec2> anchor_;        // positions at the last rebuild                     (N)
  // The receivers are visited in cell order (slot k: agent cell_agents_[k]), where consecutive
  // receivers share their 3 x 3 cells and so the positions they read; each step's pairs are then
  // put back in receiver order.
  // slot k's candidates: candidate_[candidate_first_[k] .. candidate_first_[k + 1]), each as
  // sender << 32 | the sender's slot, senders ascending (cell_placed_[slot]: its position now)
  // (candidate_ and chosen_ are written before they are read, so never zeroed: OverwriteBuffer)
  std::vector<std::int64_t> candidate_first_;
  core::OverwriteBuffer<std::uint64_t> candidate_;
  core::OverwriteBuffer<std::uint32_t> candidate_slot_;  // the same, the slot alone (what a step reads)
  // per receiver i, in receiver order: its place in chosen_, the count of its pairs this step
  // followed by room for all its candidates, each the sender or ~sender where not carried;
  // chosen_at_: the same places by slot (the pass in cell order reads them in turn)
  std::vector<std::int64_t> chosen_first_, chosen_at_;
  std::vector<std::int32_t> chosen_count_;  // the rebuild's candidates per receiver
  core::OverwriteBuffer<std::int32_t> chosen_;
  bool have_candidates_ = false;
  std::vector<std::int32_t> receiver_list_;  // only_receivers: ascending (empty: every agent)
  std::vector<std::uint8_t> is_receiver_;     // only_receivers: per agent                       (N)
  const std::uint8_t* present_ = nullptr;     // hear_only: per agent (null: every agent)
  bool lists(std::int32_t i) const { return is_receiver_.empty() || is_receiver_[static_cast<std::size_t>(i)] != 0; }
};

}  // namespace vipro::sim
