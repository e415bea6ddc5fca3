// `vipro analyze --ranks R`: the memory the budget counts (memory_limit_gib), for one process or
// per rank of a run split over R MPI ranks (docs/distributed.md), and the fewest ranks it needs.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "analyze_report.hpp"

namespace vipro::app {

namespace {

// a disk's links are the radio's, step by step: the estimate (and the budget) counts none of them
constexpr const char* radio_links = "the radio's links (a disk's are not known before the run)";

std::string gib_text(double gib) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g GiB", gib);
  return buf;
}

std::string needed_text(const MemoryReport& m) {
  const int n = m.estimate.ranks_needed;
  if (n == 0)
    return m.disk ? "no number of ranks fits it (a split disk run keeps every agent's delay history on every rank)"
                  : "no number of ranks fits it (every rank loads the whole graph and x(0) first)";
  return n == 1 ? "one process fits it" : "it needs " + std::to_string(n) + " ranks of this machine's memory";
}

}  // namespace

std::string memory_text(const MemoryReport& m) {
  const scene::MemoryEstimate& e = m.estimate;
  std::ostringstream txt;
  if (e.ranks <= 1)
    txt << "  memory      one process: about " << gib_text(e.rank_gib);
  else
    txt << "  memory      over " << e.ranks << " ranks: about " << gib_text(e.rank_gib) << " per rank (the whole graph and "
        << "x(0) it loads first: " << gib_text(e.load_gib) << "; "
        << (m.disk ? "every agent's delay history and its block's links: " : "its block: ") << gib_text(e.run_gib) << ")";
  txt << "; memory_limit_gib = " << m.limit_gib << (e.rank_gib <= m.limit_gib ? " holds it" : " does not")
      << "; " << needed_text(m) << "\n";
  if (m.disk) txt << "              not counted: " << radio_links << "\n";
  if (e.ranks > 1)
    txt << "  split run   " << (m.split_refused ? "refused: " + *m.split_refused : "distributes all this scene needs") << "\n";
  if (const auto& p = m.partition) {
    const auto [low, high] = std::minmax_element(p->halo_agents.begin(), p->halo_agents.end());
    std::int64_t total = 0;
    for (std::int64_t h : p->halo_agents) total += h;
    // "index (rcm not narrower)" reads "index order (rcm not narrower)"
    const std::size_t why = std::min(p->order.find(" ("), p->order.size());
    txt << "  partition   " << p->order.substr(0, why) << " order" << p->order.substr(why) << ", bandwidth " << p->bandwidth << "; halo " << *low << ".." << *high
        << " agents per rank (" << total << " over " << e.ranks << " ranks); " << p->messages << " messages and "
        << p->values_per_row << " values per row of an exchange\n";
  }
  return txt.str();
}

nlohmann::ordered_json memory_json(const MemoryReport& m) {
  const scene::MemoryEstimate& e = m.estimate;
  nlohmann::ordered_json j;
  j["ranks"] = e.ranks;
  j["per_rank_gib"] = e.rank_gib;
  j["load_gib"] = e.load_gib;
  j["block_gib"] = e.run_gib;
  j["limit_gib"] = m.limit_gib;
  j["fits"] = m.fits();
  j["ranks_needed"] = e.ranks_needed > 0 ? nlohmann::ordered_json(e.ranks_needed) : nlohmann::ordered_json(nullptr);
  j["split_refused"] = m.split_refused ? nlohmann::ordered_json(*m.split_refused) : nlohmann::ordered_json(nullptr);
  j["uncounted"] = m.disk ? nlohmann::ordered_json(radio_links) : nlohmann::ordered_json(nullptr);
  return j;
}

nlohmann::ordered_json partition_json(const PartitionReport& p) {
  nlohmann::ordered_json j;
  j["order"] = p.order;
  j["bandwidth"] = p.bandwidth;
  j["halo_agents"] = p.halo_agents;
  j["messages_per_exchange"] = p.messages;
  j["values_per_row"] = p.values_per_row;
  return j;
}

std::string memory_only_text(const std::string& head, const MemoryReport& m) {
  return head + "\n" + memory_text(m) + "  spectrum    not analysed: " + m.not_analysed + "\n";
}

nlohmann::ordered_json memory_only_json(const std::string& scene, const MemoryReport& m) {
  nlohmann::ordered_json j;
  j["scene"] = scene;
  j["memory"] = memory_json(m);
  if (m.partition) j["partition"] = partition_json(*m.partition);
  j["not_analysed"] = m.not_analysed;
  return j;
}

}  // namespace vipro::app
