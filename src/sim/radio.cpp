#include "radio.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "vipro/core/counter_rng.hpp"
#include "vipro/core/large_pages.hpp"
#include "vipro/physics/arena.hpp"

namespace vipro::sim {

namespace {

// keys (sender << 32 | slot, no two with one sender) in ascending order, each put at its rank: the
// count of smaller senders, a sum over all of them with no branch (m² compares, which gcc makes
// four at a time). A comparison sort of a receiver's ~15 candidates mispredicts at about every
// step: it was a quarter of the Verlet rebuild (perf annotate).
void sort_by_rank(std::uint64_t* keys, std::size_t m) {
  constexpr std::size_t most = 64;
  if (m > most) {  // a crowd: the ranks' m² would cost more than the mispredictions
    std::sort(keys, keys + m);
    return;
  }
  std::int32_t sender[most];
  std::uint64_t key[most];
  for (std::size_t a = 0; a < m; ++a) key[a] = keys[a], sender[a] = static_cast<std::int32_t>(keys[a] >> 32);
  for (std::size_t a = 0; a < m; ++a) {
    std::int32_t rank = 0;
    for (std::size_t b = 0; b < m; ++b) rank += sender[b] < sender[a] ? 1 : 0;
    keys[rank] = key[a];
  }
}

}  // namespace

Radio::Radio(const scene::Model& model, core::MessageObserver* trace)
    : def_(model.consensus.def().network.radio),
      graph_(model.consensus.graph()),
      seed_(model.consensus.def().network.seed),
      map_(model.robots, model.consensus.agents()),
      two_d_(model.consensus.dimensions() == 2),
      obstacles_(model.physics.obstacles),
      robots_def_(model.robots),
      reach_(physics::body_reach(model.robots)),
      range_inside_(def_.range * def_.range * (1.0 - 1e-12)),
      range_outside_(def_.range * def_.range * (1.0 + 1e-12)),
      trace_(trace) {
  for (const physics::Obstacle& o : obstacles_) bounds_.push_back(physics::bounds_of(o));
  const auto n = static_cast<std::size_t>(graph_.agents());
  for (std::int32_t i = 0; i < graph_.agents(); ++i)
    for (auto e = graph_.offsets()[static_cast<std::size_t>(i)]; e < graph_.offsets()[static_cast<std::size_t>(i) + 1]; ++e)
      receiver_.push_back(i);
  now_.resize(n);
  if (trace_) {
    window_ = model.consensus.def().network.history_depth(model.consensus.delay()) + 1;
    kept_.resize(static_cast<std::size_t>(window_) * n);
  }
}

void Radio::only_receivers(std::vector<std::int32_t> agents) {
  is_receiver_.assign(static_cast<std::size_t>(graph_.agents()), 0);
  for (std::int32_t i : agents) is_receiver_[static_cast<std::size_t>(i)] = 1;
  receiver_list_ = std::move(agents);
  have_candidates_ = false;
}

physics::Vec2 Radio::position(std::int32_t i, const core::History& history, std::int64_t k) const {
  const double* row = history.row(k);
  return map_.target(i, row[i], two_d_ ? row[history.stride() + i] : 0.0);
}

void Radio::place(std::int64_t k, const core::History& history) {
  const std::int32_t n = graph_.agents();
  if (!robots_.empty()) {
    for (std::int32_t i = 0; i < n; ++i) now_[static_cast<std::size_t>(i)] = {robots_[static_cast<std::size_t>(i)].pose.x,
                                                                             robots_[static_cast<std::size_t>(i)].pose.y};
  } else {
    const double* row = history.row(k);
    for (std::int32_t i = 0; i < n; ++i)
      now_[static_cast<std::size_t>(i)] = map_.target(i, row[i], two_d_ ? row[history.stride() + i] : 0.0);
  }
  if (def_.robots_block && !robots_.empty()) place_bodies();
  if (trace_)
    std::copy(now_.begin(), now_.end(), kept_.begin() + static_cast<std::ptrdiff_t>((k % window_) * n));
}

double Radio::distance(physics::Vec2 a, physics::Vec2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  return std::sqrt(dx * dx + dy * dy);  // not hypot: 5x slower, and no overflow to guard against here
}

void Radio::place_bodies() {
  const std::size_t n = robots_.size();
  bodies_.resize(n);
  by_x_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    physics::place_chassis(robots_def_, robots_[i].pose, bodies_[i]);
    by_x_[i] = {robots_[i].pose.x, static_cast<std::int32_t>(i)};
  }
  std::sort(by_x_.begin(), by_x_.end(), [](const ByX& p, const ByX& q) { return p.x != q.x ? p.x < q.x : p.robot < q.robot; });
}

// whether a robot other than the two stands on the straight path between them: only the robots
// whose centres lie within body reach of the path's box are tested (a binary search by x)
bool Radio::robot_between(std::int32_t from, std::int32_t to) const {
  const physics::Vec2 a = now_[static_cast<std::size_t>(from)], b = now_[static_cast<std::size_t>(to)];
  const double lo_x = std::min(a.x, b.x) - reach_, hi_x = std::max(a.x, b.x) + reach_;
  const double lo_y = std::min(a.y, b.y) - reach_, hi_y = std::max(a.y, b.y) + reach_;
  auto it = std::lower_bound(by_x_.begin(), by_x_.end(), lo_x, [](const ByX& p, double x) { return p.x < x; });
  for (; it != by_x_.end() && it->x <= hi_x; ++it) {
    if (it->robot == from || it->robot == to) continue;
    const physics::Obstacle& body = bodies_[static_cast<std::size_t>(it->robot)];
    if (body.center.y < lo_y || body.center.y > hi_y) continue;
    if (physics::crosses(body, a, b)) return true;
  }
  return false;
}

// whether carries() decides by range alone: then carry() and reach() need no call per link, nor a
// square root away from range (a condition added to carries() must clear this)
bool Radio::range_alone() const { return !def_.line_of_sight && !def_.path_loss && bodies_.empty(); }

bool Radio::carries(std::int32_t from, std::int32_t to, double d, std::uint64_t link, std::int64_t k) const {
  if (d > def_.range) return false;
  const physics::Vec2 a = now_[static_cast<std::size_t>(from)], b = now_[static_cast<std::size_t>(to)];
  if (!bodies_.empty() && robot_between(from, to)) return false;
  std::int32_t walls = 0;
  if (def_.line_of_sight || (def_.path_loss && def_.wall_attenuation_db > 0.0)) {
    const double lo_x = std::min(a.x, b.x), hi_x = std::max(a.x, b.x), lo_y = std::min(a.y, b.y), hi_y = std::max(a.y, b.y);
    for (std::size_t q = 0; q < obstacles_.size(); ++q) {
      const physics::Bounds& bb = bounds_[q];
      if (bb.max_x < lo_x || bb.min_x > hi_x || bb.max_y < lo_y || bb.min_y > hi_y) continue;
      if (!physics::crosses(obstacles_[q], a, b)) continue;
      if (def_.line_of_sight) return false;
      ++walls;
    }
  }
  if (!def_.path_loss) return true;
  const double shadow =
      def_.shadowing_db > 0.0
          ? def_.shadowing_db * core::counter_normal(seed_, link, static_cast<std::uint64_t>(k), core::Stream::radio)
          : 0.0;
  const double loss = def_.path_loss_db_at_1m + 10.0 * def_.path_loss_exponent * std::log10(std::max(d, 1e-3)) + shadow +
                      def_.wall_attenuation_db * walls;
  return def_.tx_power_dbm - loss >= def_.sensitivity_dbm;
}

// A radio of range alone decides by the squared distance, taking the root only within a hair of
// range² (the same verdicts as carries()).
void Radio::carry(std::int64_t k, const core::History& history, std::span<std::uint8_t> carried) {
  place(k, history);
  const auto from = graph_.neighbours();
  const bool range_only = range_alone();
  for (std::size_t e = 0; e < carried.size(); ++e) {
    const physics::Vec2 a = now_[static_cast<std::size_t>(from[e])], b = now_[static_cast<std::size_t>(receiver_[e])];
    if (range_only) {
      const double dx = b.x - a.x, dy = b.y - a.y, s = dx * dx + dy * dy;
      if (s < range_inside_ || s > range_outside_) {
        carried[e] = s < range_inside_ ? 1 : 0;
        continue;
      }
    }
    carried[e] = carries(from[e], receiver_[e], distance(a, b), e, k) ? 1 : 0;
  }
}

// The disk's candidates: the agents sorted into square cells (a counting sort, in index order
// within each), then for each agent the pairs its 3 x 3 cells put within range + skin, senders
// ascending. The cells are a hair wider than range + skin, and so is the test (the hair: no pair
// the exact test accepts is missed by rounding the other way); at most about 4 cells per agent, so
// an agent far from the rest widens the cells, not the memory (as navigation's NeighbourGrid, whose
// nearest-first results this needs no copy or sort of).
void Radio::rebuild_candidates() {
  const std::int32_t n = graph_.agents();
  const double radius = (def_.range + skin_) * (1.0 + 1e-9), r2 = radius * radius;
  double lo_x = now_[0].x, hi_x = lo_x, lo_y = now_[0].y, hi_y = lo_y;
  for (const physics::Vec2& p : now_) lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  double cell = std::max(radius, 1e-6);
  const double budget = 4.0 * static_cast<double>(n) + 16.0;
  while (((hi_x - lo_x) / cell + 1.0) * ((hi_y - lo_y) / cell + 1.0) > budget) cell *= 2.0;
  const std::int64_t cols = static_cast<std::int64_t>((hi_x - lo_x) / cell) + 1, rows = static_cast<std::int64_t>((hi_y - lo_y) / cell) + 1;
  const auto column = [&](double x) { return std::clamp(static_cast<std::int64_t>((x - lo_x) / cell), std::int64_t{0}, cols - 1); };
  const auto row = [&](double y) { return std::clamp(static_cast<std::int64_t>((y - lo_y) / cell), std::int64_t{0}, rows - 1); };
  cell_first_.assign(static_cast<std::size_t>(cols * rows) + 1, 0);
  for (const physics::Vec2& p : now_) ++cell_first_[static_cast<std::size_t>(row(p.y) * cols + column(p.x)) + 1];
  for (std::size_t c = 1; c < cell_first_.size(); ++c) cell_first_[c] += cell_first_[c - 1];
  cell_fill_.assign(cell_first_.begin(), cell_first_.end() - 1);
  cell_agents_.resize(static_cast<std::size_t>(n)), cell_placed_.resize(static_cast<std::size_t>(n));
  for (std::int32_t i = 0; i < n; ++i) {
    const physics::Vec2 p = now_[static_cast<std::size_t>(i)];
    const std::uint32_t k = cell_fill_[static_cast<std::size_t>(row(p.y) * cols + column(p.x))]++;
    cell_agents_[k] = i, cell_placed_[k] = p;
  }
  candidate_first_.assign(static_cast<std::size_t>(n) + 1, 0);
  chosen_count_.assign(static_cast<std::size_t>(n), 0);
  // the agents of cell c0's 3 x 3 cells
  const auto around_cell = [&](std::int64_t c0) {
    const std::int64_t cx = c0 % cols, cy = c0 / cols;
    const std::int64_t y0 = std::max<std::int64_t>(0, cy - 1), y1 = std::min(rows - 1, cy + 1);
    const std::int64_t x0 = std::max<std::int64_t>(0, cx - 1), x1 = std::min(cols - 1, cx + 1);
    std::size_t around = 0;
    for (std::int64_t y = y0; y <= y1; ++y)
      around += cell_first_[static_cast<std::size_t>(y * cols + x1) + 1] - cell_first_[static_cast<std::size_t>(y * cols + x0)];
    return around;
  };
  // every agent of the 3 x 3 cells is written, and counted only when within radius + skin (no
  // branch to mispredict), so candidate_ needs room for all of them: sized once to that bound (it
  // was doubled as it filled, each time zeroing and copying tens of MB; only the pages the pass
  // writes are ever touched). A bound far above a spread swarm's (~40 per agent, ~60 once it has
  // drawn together), as when the agents crowd into a few cells, is not reserved up front: the
  // buffer then grows as it fills, as before, and a crowd too large for memory reaches the
  // exchange's link limit and its message rather than a failed allocation here.
  std::size_t bound = 0;
  for (std::int64_t c0 = 0; c0 < cols * rows; ++c0)
    bound += (cell_first_[static_cast<std::size_t>(c0) + 1] - cell_first_[static_cast<std::size_t>(c0)]) * around_cell(c0);
  candidate_.assign_unwritten(std::min(bound, 128 * static_cast<std::size_t>(n) + 1024));
  std::uint64_t* out = candidate_.data();
  std::size_t used = 0;
  for (std::int64_t c0 = 0; c0 < cols * rows; ++c0) {
    const std::int64_t cx = c0 % cols, cy = c0 / cols;
    const std::int64_t y0 = std::max<std::int64_t>(0, cy - 1), y1 = std::min(rows - 1, cy + 1);
    const std::int64_t x0 = std::max<std::int64_t>(0, cx - 1), x1 = std::min(cols - 1, cx + 1);
    const std::size_t around = around_cell(c0);
    for (std::uint32_t k0 = cell_first_[static_cast<std::size_t>(c0)]; k0 < cell_first_[static_cast<std::size_t>(c0) + 1]; ++k0) {
      const std::int32_t i = cell_agents_[k0];
      const physics::Vec2 p = cell_placed_[k0];
      const std::size_t start = used;
      if (!lists(i)) {  // no pairs listed: none needed
        candidate_first_[k0 + 1] = static_cast<std::int64_t>(used);
        continue;
      }
      if (candidate_.size() < used + around) {  // the first `used` kept
        candidate_.resize(used);
        candidate_.resize(2 * (used + around));
        out = candidate_.data();
      }
      for (std::int64_t y = y0; y <= y1; ++y)  // a row of cells is one run of slots
        for (std::uint32_t k = cell_first_[static_cast<std::size_t>(y * cols + x0)];
             k < cell_first_[static_cast<std::size_t>(y * cols + x1) + 1]; ++k) {
          const double dx = cell_placed_[k].x - p.x, dy = cell_placed_[k].y - p.y;
          out[used] = static_cast<std::uint64_t>(cell_agents_[k]) << 32 | k;
          used += (cell_agents_[k] != i) & (dx * dx + dy * dy <= r2);
        }
      sort_by_rank(out + start, used - start);  // by sender
      candidate_first_[k0 + 1] = static_cast<std::int64_t>(used);
      chosen_count_[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(used - start);
    }
  }
  // a step reads each candidate's slot alone (its sender is cell_agents_ there): half the bytes
  candidate_slot_.assign_unwritten(used);
  for (std::size_t c = 0; c < used; ++c) candidate_slot_[c] = static_cast<std::uint32_t>(out[c]);
  // receiver i's place in chosen_: its count, then room for every candidate
  chosen_first_.resize(static_cast<std::size_t>(n) + 1);
  chosen_first_[0] = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) chosen_first_[i + 1] = chosen_first_[i] + 1 + chosen_count_[i];
  chosen_.assign_unwritten(static_cast<std::size_t>(chosen_first_.back()));
  chosen_at_.resize(static_cast<std::size_t>(n));
  for (std::size_t k0 = 0; k0 < chosen_at_.size(); ++k0) chosen_at_[k0] = chosen_first_[static_cast<std::size_t>(cell_agents_[k0])];
  anchor_ = now_;
  have_candidates_ = true;
}

// whether every agent is still within skin / 2 of where it stood at the rebuild: then two agents
// within range now were within range + skin then, so among the candidates
bool Radio::candidates_hold() const {
  if (!have_candidates_) return false;
  const double limit = 0.25 * skin_ * skin_ * (1.0 - 1e-9);  // (skin / 2)², a hair inside
  for (std::size_t i = 0; i < now_.size(); ++i) {
    const double dx = now_[i].x - anchor_[i].x, dy = now_[i].y - anchor_[i].y;
    if (dx * dx + dy * dy >= limit) return false;
  }
  return true;
}

// the disk: each receiver's candidates within range, then the radio's own test. The positions are
// gathered once per step into cell order, where a receiver's candidates lie in three short runs
// (not ~15 agents anywhere in memory). The distance is
// the grid's formula (sender minus receiver, squared, summed), so the pairs and their bits are
// those of a grid built every step. Its square root is taken only where it decides (a squared
// distance within a hair of range²) or where the radio needs it: a radio of range alone carries
// every pair in reach.
void Radio::reach(std::int64_t k, const core::History& history, std::vector<core::Reach>& pairs) {
  place(k, history);
  if (skin_ == 0.0) skin_ = 0.2 * def_.range;
  if (!candidates_hold()) rebuild_candidates();
  else
    for (std::size_t slot = 0; slot < cell_agents_.size(); ++slot) cell_placed_[slot] = now_[static_cast<std::size_t>(cell_agents_[slot])];
  const std::int32_t n = graph_.agents();
  // locals, not members: a store through `out` would otherwise reload them at every candidate
  const double inside = range_inside_, outside = range_outside_;
  const double range2 = def_.range * def_.range, near = 1e-11 * range2;  // near: ten times the hair
  const std::uint32_t* candidate = candidate_slot_.data();
  const std::int32_t* agent_at = cell_agents_.data();
  const std::int64_t* first = candidate_first_.data();
  const physics::Vec2* placed = cell_placed_.data();
  std::int32_t* chosen = chosen_.data();
  std::size_t total = 0;
  // one loop for each kind of radio (no test of the kind at every candidate)
  // hear_only: a sender whose row is stale here is never a pair (a branch in one loop only: the
  // single process's has none)
  const std::uint8_t* present = present_;
  const auto pass = [&](auto range_alone_tag, auto some_heard_tag) {
    constexpr bool range_only = decltype(range_alone_tag)::value;
    constexpr bool some_heard = decltype(some_heard_tag)::value;
    for (std::size_t k0 = 0; k0 < cell_agents_.size(); ++k0) {
      const std::int32_t i = cell_agents_[k0];
      const physics::Vec2 p = placed[k0];
      std::int32_t* out = chosen + chosen_at_[k0] + 1;
      std::int32_t m = 0;
      const std::int64_t end = first[k0 + 1];
      for (auto c = first[k0]; c < end; ++c) {
        const std::uint32_t slot = candidate[c];
        const std::int32_t from = agent_at[slot];
        if constexpr (some_heard)
          if (present[from] == 0) continue;
        const physics::Vec2 q = placed[slot];  // now_[from]
        const double dx = q.x - p.x, dy = q.y - p.y, s = dx * dx + dy * dy;
        if constexpr (range_only) {
          // written, and kept only when surely in range; the one branch is on the rare squared
          // distance within a hair of range² (a branch on in / out of range, taken for a third of
          // the candidates at random, was most of this loop's time). `near` makes that one
          // comparison, a superset of [inside, outside]: gcc makes two branches of
          // s >= inside && s <= outside, the first as unpredictable as before.
          out[m] = from;
          m += s < inside;
          if (__builtin_expect(std::fabs(s - range2) <= near, 0) && !(s < inside) && s <= outside &&
              carries(from, i, std::sqrt(s), core::pair_link(i, from, n), k))
            out[m++] = from;
        } else {
          if (s > outside) continue;
          const double d = std::sqrt(s);  // what distance() gives: the same bits
          if (d > def_.range) continue;
          out[m++] = carries(from, i, d, core::pair_link(i, from, n), k) ? from : ~from;
        }
      }
      out[-1] = m;
      total += static_cast<std::size_t>(m);
    }
  };
  if (present != nullptr) {
    if (range_alone()) pass(std::true_type{}, std::true_type{});
    else pass(std::false_type{}, std::true_type{});
  } else if (range_alone()) {
    pass(std::true_type{}, std::false_type{});
  } else {
    pass(std::false_type{}, std::false_type{});
  }
  // in receiver order; pairs is not cleared first, so resize zeroes only what it gains (every
  // element is written here); a larger list is a fresh one on huge pages, with room to grow (what
  // it held need not be copied): one fault per 2 MiB, not per 4 KiB, at each growth
  if (total > pairs.capacity()) {
    pairs = {};
    core::reserve_on_huge_pages(pairs, total + total / 4);
  }
  pairs.resize(total);
  core::Reach* w = pairs.data();
  const auto list = [&](std::int32_t i) {
    const std::int32_t* in = chosen + chosen_first_[static_cast<std::size_t>(i)];
    for (std::int32_t t = 1; t <= in[0]; ++t) *w++ = {i, in[t] ^ (in[t] >> 31), in[t] >= 0};  // ~v for v < 0
  };
  if (receiver_list_.empty())
    for (std::int32_t i = 0; i < n; ++i) list(i);
  else
    for (std::int32_t i : receiver_list_) list(i);
}

void Radio::on_message(const core::MessageEvent& event) {
  if (!trace_) return;
  core::MessageEvent placed = event;
  const std::size_t base = static_cast<std::size_t>(event.sent % window_) * static_cast<std::size_t>(graph_.agents());
  const physics::Vec2 a = kept_[base + static_cast<std::size_t>(event.from)], b = kept_[base + static_cast<std::size_t>(event.to)];
  placed.placed = true;
  placed.from_x = a.x, placed.from_y = a.y, placed.to_x = b.x, placed.to_y = b.y;
  trace_->on_message(placed);
}

}  // namespace vipro::sim
