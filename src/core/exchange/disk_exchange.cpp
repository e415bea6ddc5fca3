// The disk exchange (topology "disk"): no fixed links. Each step the radio lists the pairs within
// its range (LinkGate::reach); the links a receiver holds are those pairs, the ones with a message
// in flight and the ones heard lately. One pass over the old rows and the pairs writes each link's
// flags in place and lists what changed (a pair new to the rows, a link to drop); only a step with
// changes lays the per-link arrays out again, by moving the runs of links between the changes whole
// (memmove speed, whatever the layout's order asks) within the arrays themselves. A step costs the
// links near each agent, never all N² pairs, and a few changes cost about what none do.
//
// Every draw is keyed by pair_link(to, from, N), the pair's index among all ordered pairs, so a
// disk gives the bits of a complete graph whose every link the same radio decides (tested).
//
// Messages in flight: without jitter every message lands H steps after it went out, so a link's
// messages in flight are the bits of one word (bit m: the one sent m steps ago), and a step is one
// pass over the links: send, deliver, count. With jitter they wait in one list per arrival step
// (H + 1 lists), each naming its link; a rewrite renumbers them.
#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "../counter.hpp"
#include "link_exchanges.hpp"
#include "shift_runs.hpp"
#include "vipro/core/large_pages.hpp"
#include "vipro/core/overwrite_buffer.hpp"

namespace vipro::core::detail {

namespace {

constexpr std::int64_t never = std::numeric_limits<std::int64_t>::min() / 4;  // not heard yet

struct InFlight {
  std::int64_t link;  // its index in the rows of now (rewrite renumbers)
  std::int64_t sent;
};

// One difference between the old rows and this step's, at old link `at`: a pair new to the rows
// goes in before it (insert), or the old link goes (a drop). The edits of a step, in row order, are
// all a change of rows costs beyond copying the runs of links between them.
struct Edit {
  std::int64_t at;
  std::int32_t to, from;  // insert: the new pair
  bool insert, carried;
};

// One step's view of the per-link arrays, as raw pointers (a store through a byte pointer would
// make the compiler reload every vector's), and what the step counts, summed locally.
struct StepLinks {
  std::int64_t k, timeout;
  const History& h;
  std::size_t links;
  std::int32_t dims;
  const std::int32_t *senders, *receivers;
  const std::uint8_t *in_reach, *carried;
  std::int64_t *last_heard, *held_sent;
  std::uint8_t* alive;
  double *held, *held_own;  // held_own: null unless the law reads it
  std::int64_t sent = 0, lost = 0, blocked = 0, age_total = 0, age_peak = 0, link_steps = 0;

  StepLinks(const NetworkDef& net, const History& history, std::int64_t step, LinkState& l, const std::uint8_t* reach,
            bool keep_own)
      : k(step), timeout(net.link_timeout), h(history), links(l.links()), dims(l.dimensions),
        senders(l.graph().neighbours().data()), receivers(l.receiver.data()), in_reach(reach), carried(l.carried.data()),
        last_heard(l.last_heard.data()), held_sent(l.held_sent.data()), alive(l.alive.data()), held(l.held.data()),
        held_own(keep_own ? l.held_own.data() : nullptr), age_peak(l.age_peak) {}
  // link e now holds the message sent at step `at`, from that step's row
  void hold(std::size_t e, std::int64_t at, const double* row) {
    held_sent[e] = at;
    for (std::int32_t c = 0; c < dims; ++c) {
      held[static_cast<std::size_t>(c) * links + e] = row[c * h.stride() + senders[e]];
      if (held_own) held_own[static_cast<std::size_t>(c) * links + e] = row[c * h.stride() + receivers[e]];
    }
  }
  // the same, from the row's coordinates side by side per agent (packed[j * dims + c])
  void hold_packed(std::size_t e, std::int64_t at, const double* packed, const double* row) {
    held_sent[e] = at;
    const double* value = packed + static_cast<std::size_t>(senders[e]) * static_cast<std::size_t>(dims);
    for (std::int32_t c = 0; c < dims; ++c) {
      held[static_cast<std::size_t>(c) * links + e] = value[c];
      if (held_own) held_own[static_cast<std::size_t>(c) * links + e] = row[c * h.stride() + receivers[e]];
    }
  }
  // whether link e counts (heard within link_timeout), and the age of what it holds
  void count(std::size_t e) {
    const bool counts = k - last_heard[e] <= timeout;
    alive[e] = counts ? 1 : 0;
    if (!counts) return;
    const std::int64_t age = k - held_sent[e];
    age_total += age, age_peak = std::max(age_peak, age), ++link_steps;
  }
  void add_to(LinkState& l) const {
    l.messages_sent += sent, l.messages_lost += lost, l.messages_blocked += blocked;
    l.age_total += age_total, l.age_peak = age_peak, l.link_steps += link_steps;
  }
};

class DiskExchange final : public LinkExchange {
 public:
  explicit DiskExchange(const LinkModel& m)
      : window_(static_cast<std::int64_t>(m.network.history_depth(m.base_delay)) + 1),
        agents_(m.graph.agents()),
        words_(m.network.jitter == Jitter::none && window_ <= 64),
        keep_own_(m.keep_own) {
    if (!words_) arrivals_.resize(static_cast<std::size_t>(window_));
  }
  ExchangeKind kind() const override { return ExchangeKind::disk; }
  void exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) override;

 private:
  bool in_flight(std::size_t e, std::int64_t k) const { return words_ ? flight_[e] != 0 : last_arrival_[e] >= k; }
  std::size_t scan(const LinkModel& m, std::int64_t keep_for, std::int64_t k, LinkState& l);
  void first_rows(const LinkModel& m, const History& h, std::int64_t k, LinkState& l);
  void apply_edits(const History& h, std::int64_t k, LinkState& l, std::size_t e_count);
  void list_runs(std::size_t old_count);
  void add_link(const History& h, std::int64_t k, const Edit& f, std::size_t e, std::size_t e_count, LinkState& l);
  void renumber_arrivals(std::size_t old_count);
  void step_words(const NetworkDef& net, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace);
  void step_lists(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace);

  std::int64_t window_;  // H + 1
  std::int32_t agents_;
  bool words_;           // messages in flight as one word per link (no jitter, H < 64)
  bool keep_own_;        // the law reads held_own (kept empty otherwise)
  std::vector<std::uint64_t> flight_;            // words_: bit m, the message sent m steps ago   (E)
  std::vector<std::vector<InFlight>> arrivals_;  // lists: by arrival step mod (H + 1)
  std::vector<std::int64_t> last_arrival_;       // lists: the latest arrival scheduled (fifo)   (E)
  std::vector<std::uint8_t> in_reach_;           // per link: within range this step       (E)
  std::vector<Edit> edits_;                      // this step's, from scan()
  std::vector<Run> runs_;                        // the old links between them, from list_runs()
  std::vector<std::int64_t> renumber_;           // lists: old link -> new
  // the new rows' offsets, swapped in (the old ones come back here, their memory reused by the next
  // change), and the rows' senders while apply_edits shifts them (the graph's, handed over)
  std::vector<std::int64_t> offsets_;
  std::vector<std::int32_t> senders_;
  core::OverwriteBuffer<double> packed_;  // step_words: the landing row, coordinates side by side (D x N)
};

// One pass over the old rows and this step's pairs in reach, both in (receiver, sender) order: the
// flags of every old link (in reach, carried) are written in place, and what differs is listed in
// edits_: a pair new to the rows, or a link no longer worth keeping. A link is kept while it is in
// reach, has a message in flight, or was heard within link_timeout + H steps: after that, whatever
// is still to arrive on it is fresher than what it held, so dropping it changes nothing. Returns
// the links of the new rows.
std::size_t DiskExchange::scan(const LinkModel& m, std::int64_t keep_for, std::int64_t k, LinkState& l) {
  // raw pointers and locals: a store through a byte pointer (in_reach, carried) would otherwise
  // make the compiler reload every vector's data and every member at each link
  const std::int64_t* offsets = l.graph().offsets().data();
  const std::int32_t* senders = l.graph().neighbours().data();
  const Reach* reach = l.reach.data();
  const std::size_t pairs = l.reach.size();
  std::uint8_t *in_reach = in_reach_.data(), *carried = l.carried.data();
  const std::int64_t* last_heard = l.last_heard.data();
  const std::int32_t agents = agents_;
  edits_.clear();
  // at most every pair new and every old link dropped: room for that once, on huge pages (only the
  // pages the edits fill are touched), never grown by doubling
  if (edits_.capacity() < pairs + l.links()) reserve_on_huge_pages(edits_, (pairs + l.links()) + (pairs + l.links()) / 4);
  std::size_t r = 0, drops = 0;
  for (std::int32_t i = 0; i < agents; ++i) {
    const std::int64_t end = offsets[i + 1];
    for (std::int64_t e = offsets[i]; e < end; ++e) {
      const auto u = static_cast<std::size_t>(e);
      if ((u & 7) == 0) {  // last_heard, read only for the links out of reach: a line asked for ahead
        const std::int64_t* ahead = last_heard + u + 64;
        __builtin_prefetch(ahead);
        asm volatile("" : : "r"(ahead));
      }
      const std::int32_t j = senders[u];
      for (; r < pairs && reach[r].to == i && reach[r].from < j; ++r) edits_.push_back({e, i, reach[r].from, true, reach[r].carried});
      const bool reached = r < pairs && reach[r].to == i && reach[r].from == j;
      in_reach[u] = reached ? 1 : 0, carried[u] = reached && reach[r].carried ? 1 : 0;
      if (reached) ++r;
      else if (k - last_heard[u] > keep_for && !in_flight(u, k)) edits_.push_back({e, i, j, false, false}), ++drops;
    }
    for (; r < pairs && reach[r].to == i; ++r) edits_.push_back({end, i, reach[r].from, true, reach[r].carried});
  }
  const std::size_t e_count = l.links() + (edits_.size() - drops) - drops;
  check_link_limit(m, k, e_count);
  return e_count;
}

// No old links (step 0, or a swarm that had none): the new rows are the pairs in reach as they
// come, each started as add_link starts it. What scan and apply_edits would do, without listing
// every pair as an edit first (24 B a pair, all in fresh pages, at step 0).
void DiskExchange::first_rows(const LinkModel& m, const History& h, std::int64_t k, LinkState& l) {
  const std::vector<Reach>& reach = l.reach;
  const std::size_t e_count = reach.size(), dims = static_cast<std::size_t>(l.dimensions);
  check_link_limit(m, k, e_count);
  offsets_.assign(static_cast<std::size_t>(agents_) + 1, 0);
  for (const Reach& p : reach) ++offsets_[static_cast<std::size_t>(p.to) + 1];
  std::partial_sum(offsets_.begin(), offsets_.end(), offsets_.begin());
  senders_ = l.dynamic_rows().release_neighbours();
  resize_on_huge_pages(senders_, e_count), resize_on_huge_pages(l.receiver, e_count);
  resize_on_huge_pages(l.held, dims * e_count), resize_on_huge_pages(l.held_sent, e_count);
  resize_on_huge_pages(l.last_heard, e_count), resize_on_huge_pages(l.carried, e_count);
  resize_on_huge_pages(in_reach_, e_count);
  if (keep_own_) resize_on_huge_pages(l.held_own, dims * e_count);
  if (words_) resize_on_huge_pages(flight_, e_count);
  else resize_on_huge_pages(last_arrival_, e_count);
  for (std::size_t e = 0; e < e_count; ++e) add_link(h, k, {0, reach[e].to, reach[e].from, true, reach[e].carried}, e, e_count, l);
  l.dynamic_rows().swap_rows(offsets_, senders_);
  ++l.rows_version;
  l.alive.resize(e_count);
}

// the runs of old links between this step's edits (old_count links before them)
void DiskExchange::list_runs(std::size_t old_count) {
  runs_.clear();
  std::size_t from = 0, to = 0;  // the next old link, and where it goes
  for (const Edit& f : edits_) {
    const auto at = static_cast<std::size_t>(f.at);
    if (at > from) runs_.push_back({from, to, at - from});
    to += at - from, from = at;
    if (f.insert) ++to;
    else ++from;
  }
  if (old_count > from) runs_.push_back({from, to, old_count - from});
}

// a pair new to the rows, as new link e: nothing heard yet, except at step 0, where x_j(0) stands
// for the past of the pairs the radio carries (as the general exchange starts its links)
void DiskExchange::add_link(const History& h, std::int64_t k, const Edit& f, std::size_t e, std::size_t e_count,
                            LinkState& l) {
  const std::size_t dims = static_cast<std::size_t>(h.dimensions());
  senders_[e] = f.from, l.receiver[e] = f.to, l.carried[e] = f.carried ? 1 : 0, in_reach_[e] = 1;
  for (std::size_t c = 0; c < dims; ++c) {
    l.held[c * e_count + e] = h.initial()[static_cast<std::int64_t>(c) * h.stride() + f.from];
    if (keep_own_) l.held_own[c * e_count + e] = h.initial()[static_cast<std::int64_t>(c) * h.stride() + f.to];
  }
  l.held_sent[e] = k == 0 ? 0 : -1;
  l.last_heard[e] = k == 0 && f.carried ? 0 : never;
  if (words_) flight_[e] = 0;
  else last_arrival_[e] = -1;
}

// The new rows from the old and the edits: the runs of old links between edits are moved whole
// within each array, the new pairs written where they go, the dropped links overwritten. The rows'
// order is the merge's (receiver, then sender), so nothing downstream sees the difference.
void DiskExchange::apply_edits(const History& h, std::int64_t k, LinkState& l, std::size_t e_count) {
  const std::size_t old_count = l.links();
  const std::size_t dims = static_cast<std::size_t>(l.dimensions), own_dims = keep_own_ ? dims : 0;
  // the rows' ends move by the edits of the rows before them
  const std::span<const std::int64_t> old_offsets = l.graph().offsets();
  offsets_.resize(old_offsets.size());
  offsets_[0] = 0;
  std::int64_t shift = 0;
  std::size_t q = 0;
  for (std::int32_t i = 0; i < agents_; ++i) {
    for (; q < edits_.size() && edits_[q].to == i; ++q) shift += edits_[q].insert ? 1 : -1;
    offsets_[static_cast<std::size_t>(i) + 1] = old_offsets[static_cast<std::size_t>(i) + 1] + shift;
  }
  list_runs(old_count);
  senders_ = l.dynamic_rows().release_neighbours();
  shift_runs(senders_, runs_, 1, old_count, e_count);
  shift_runs(l.receiver, runs_, 1, old_count, e_count);
  shift_runs(l.held, runs_, dims, old_count, e_count);
  shift_runs(l.held_own, runs_, own_dims, old_count, e_count);
  shift_runs(l.held_sent, runs_, 1, old_count, e_count);
  shift_runs(l.last_heard, runs_, 1, old_count, e_count);
  shift_runs(l.carried, runs_, 1, old_count, e_count);
  shift_runs(in_reach_, runs_, 1, old_count, e_count);
  if (words_) {
    shift_runs(flight_, runs_, 1, old_count, e_count);
  } else {
    shift_runs(last_arrival_, runs_, 1, old_count, e_count);
    renumber_.assign(old_count, -1);
    for (const Run& r : runs_)
      std::iota(renumber_.begin() + static_cast<std::ptrdiff_t>(r.from),
                renumber_.begin() + static_cast<std::ptrdiff_t>(r.from + r.count), static_cast<std::int64_t>(r.to));
  }
  std::size_t from = 0, to = 0;  // the next old link, and where it goes
  for (const Edit& f : edits_) {
    const auto at = static_cast<std::size_t>(f.at);
    to += at - from, from = at;
    if (f.insert) add_link(h, k, f, to++, e_count, l);
    else ++from;
  }
  l.dynamic_rows().swap_rows(offsets_, senders_);
  ++l.rows_version;
  l.alive.resize(e_count);
  if (!words_) renumber_arrivals(old_count);
}

// the messages in flight name their links by the new rows (merge() kept every link with one)
void DiskExchange::renumber_arrivals(std::size_t old_count) {
  for (std::vector<InFlight>& list : arrivals_)
    for (InFlight& f : list) {
      const std::int64_t e = static_cast<std::size_t>(f.link) < old_count ? renumber_[static_cast<std::size_t>(f.link)] : -1;
      if (e < 0) throw std::logic_error("disk exchange: a message in flight on a link the merge dropped");
      f.link = e;
    }
}

// No jitter: this step's message on every pair in reach is blocked by the radio, lost, or becomes
// bit 0 of its link's word; the bit of H steps ago lands now. The trace (the lost at their send,
// then what lands) is told in the order the lists give, by a pass for each.
void DiskExchange::step_words(const NetworkDef& net, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) {
  const std::uint64_t key = step_key(net.seed, static_cast<std::uint64_t>(k), stream_message);
  const bool lossy = net.loss_model == LossModel::bernoulli;
  const double loss = net.loss;
  const std::uint64_t landing = std::uint64_t{1} << (window_ - 1);
  const std::int64_t then = k - window_ + 1;  // the send step landing now
  const double* sent_row = h.row(k);
  const double* then_row = then >= 0 ? h.row(then) : nullptr;
  const std::int32_t agents = agents_;
  std::uint64_t* flight = flight_.data();
  StepLinks s(net, h, k, l, in_reach_.data(), keep_own_);
  // What lands is read at each link's sender, in no order the cache can follow (the receivers'
  // indices are not their places): with the coordinates in D separate rows, each value landing
  // is D cache misses; copied side by side first (one pass over N agents), it is one, at a cost
  // of 2·D·N sequential loads and stores against D·E scattered ones (E ≈ 10 N on a swarm).
  const double* packed = nullptr;
  if (then_row && h.dimensions() > 1) {
    const auto d = static_cast<std::size_t>(h.dimensions()), n = static_cast<std::size_t>(agents_);
    packed_.assign_unwritten(d * n);
    double* out = packed_.data();
    for (std::size_t c = 0; c < d; ++c) {
      const double* in = then_row + static_cast<std::int64_t>(c) * h.stride();
      for (std::size_t j = 0; j < n; ++j) out[j * d + c] = in[j];
    }
    packed = out;
  }
  auto send = [&](std::size_t e) {
    std::uint64_t word = flight[e] << 1;
    if (s.in_reach[e]) {
      ++s.sent;
      const bool dropped = lossy && loss_uniform(mix_bits(key, pair_link(s.receivers[e], s.senders[e], agents))) < loss;
      if (dropped || !s.carried[e]) {
        ++s.lost, s.blocked += s.carried[e] ? 0 : 1;
        if (trace) trace->on_message({k, -1, s.senders[e], s.receivers[e], sent_row[s.senders[e]], false});
      } else {
        word |= 1;
      }
    }
    flight[e] = word;
  };
  auto land = [&](std::size_t e) {
    if (!(flight[e] & landing)) return;
    flight[e] &= ~landing;
    s.last_heard[e] = k;
    if (packed) s.hold_packed(e, then, packed, then_row);
    else s.hold(e, then, then_row);
    if (trace) trace->on_message({then, k, s.senders[e], s.receivers[e], then_row[s.senders[e]], true});
  };
  // what lands is read from the row of H steps ago at each sender: one cache miss per link (perf:
  // most of this pass) unless asked for a few links ahead; 48 rather than 16: at 4·10⁵ agents the
  // rows of two 3.2 MB coordinates miss the cache, and 16 links (~90 ns) hid too little of it
  // (the 400 k moving swarm: 7.50 / 7.13 s CPU against 7.10 / 6.97 s, two runs each)
  const std::size_t ahead = 48;
  // (gcc 12 at -O3 emits none of two or more prefetches in this loop unless their addresses are
  // held live by an empty asm: the objdump of disk_exchange.cpp.o shows prefetcht0 with it only)
  const std::size_t dims = then_row ? static_cast<std::size_t>(h.dimensions()) : 0;
  auto prefetch = [&](std::size_t e) {
    if (e + ahead >= s.links) return;
    const std::int64_t j = s.senders[e + ahead];
    if (packed) {  // the first and last coordinate: one line, or the two a value straddles
      const double* at = packed + static_cast<std::size_t>(j) * dims;
      const double* last = at + (dims - 1);
      __builtin_prefetch(at);
      __builtin_prefetch(last);
      asm volatile("" : : "r"(at), "r"(last));
      return;
    }
    for (std::size_t c = 0; c < dims; ++c) {
      const double* at = then_row + static_cast<std::int64_t>(c) * h.stride() + j;
      __builtin_prefetch(at);
      asm volatile("" : : "r"(at));
    }
  };
  if (trace) {
    for (std::size_t e = 0; e < s.links; ++e) send(e);
    for (std::size_t e = 0; e < s.links; ++e) prefetch(e), land(e), s.count(e);
  } else {
    for (std::size_t e = 0; e < s.links; ++e) prefetch(e), send(e), land(e), s.count(e);
  }
  s.add_to(l);
}

// With jitter: the same draws, loss then jitter, as the general exchange; a message waits on its
// arrival step's list, and the receiver keeps the freshest. Two that land together: the older is
// traced as not used, as the general exchange does.
void DiskExchange::step_lists(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) {
  const NetworkDef& net = m.network;
  const std::uint64_t key = step_key(net.seed, static_cast<std::uint64_t>(k), stream_message);
  const double* row = h.row(k);
  StepLinks s(net, h, k, l, in_reach_.data(), keep_own_);
  for (std::size_t e = 0; e < s.links; ++e) {
    if (!s.in_reach[e]) continue;  // out of range: no message at all
    const std::int32_t to = s.receivers[e], from = s.senders[e];
    ++s.sent;
    const std::uint64_t bits = mix_bits(key, pair_link(to, from, agents_));
    const bool dropped = net.loss_model == LossModel::bernoulli && loss_uniform(bits) < net.loss;
    if (dropped || !s.carried[e]) {
      ++s.lost, s.blocked += s.carried[e] ? 0 : 1;
      if (trace) trace->on_message({k, -1, from, to, row[from], false});
      continue;
    }
    std::int64_t arrival = k + m.base_delay + jitter_steps(net, jitter_uniform(bits));
    if (net.delivery == Delivery::fifo) arrival = std::max(arrival, last_arrival_[e]);
    last_arrival_[e] = arrival;
    arrivals_[static_cast<std::size_t>(arrival % window_)].push_back({static_cast<std::int64_t>(e), k});
  }
  std::vector<InFlight>& due = arrivals_[static_cast<std::size_t>(k % window_)];
  for (const InFlight& f : due) {
    const auto e = static_cast<std::size_t>(f.link);
    s.last_heard[e] = k;
    if (f.sent >= s.held_sent[e]) s.hold(e, f.sent, h.row(f.sent));
  }
  if (trace)
    for (const InFlight& f : due) {
      const auto e = static_cast<std::size_t>(f.link);
      trace->on_message({f.sent, k, s.senders[e], s.receivers[e], h.row(f.sent)[s.senders[e]], s.held_sent[e] == f.sent});
    }
  due.clear();
  for (std::size_t e = 0; e < s.links; ++e) s.count(e);
  s.add_to(l);
}

void DiskExchange::exchange(const LinkModel& m, const History& h, std::int64_t k, LinkState& l, MessageObserver* trace) {
  const std::int64_t keep_for = static_cast<std::int64_t>(m.network.link_timeout) + window_ - 1;
  if (l.links() == 0 && !l.reach.empty()) {
    first_rows(m, h, k, l);
  } else {
    const std::size_t e_count = scan(m, keep_for, k, l);
    if (!edits_.empty()) apply_edits(h, k, l, e_count);
  }
  if (words_) step_words(m.network, h, k, l, trace);
  else step_lists(m, h, k, l, trace);
  l.up = l.alive.data();
  ++l.exchanges;
}

}  // namespace

std::unique_ptr<LinkExchange> make_disk_exchange(const LinkModel& model) {
  return std::make_unique<DiskExchange>(model);
}

}  // namespace vipro::core::detail
