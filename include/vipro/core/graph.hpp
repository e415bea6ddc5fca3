#pragma once
// Communication graphs as sparse neighbour lists (CSR).
//
// Agent i receives from its neighbours j with weight a_ij > 0. Row i of the CSR lists i's neighbours
// in ascending order (the ring lists i-1 before i+1; a graph from_links in the order given), which
// fixes the order of the floating-point sum in the consensus update, so every graph builder gives a
// bit-reproducible run.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vipro::core {

// A graph that cannot be built (disconnected, malformed); the scene loader adds the position.
class GraphError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class Topology { ring, path, star, complete, grid, random, custom, disk };

std::string_view to_string(Topology t);

// One weighted directed edge: `to` receives from `from` with weight `weight` (a_{to,from}).
struct Edge {
  std::int32_t to = 0;
  std::int32_t from = 0;
  double weight = 1.0;
};

class Graph {
 public:
  Graph() = default;

  // Builders. Each throws GraphError with a message a user can act on.
  static Graph ring(std::int32_t n);                  // n >= 3: i-1 and i+1 modulo n
  static Graph path(std::int32_t n);                  // n >= 2: i-1 and i+1 where they exist
  static Graph star(std::int32_t n);                  // n >= 2: agent 0 is the hub
  static Graph complete(std::int32_t n);              // n >= 2: everyone hears everyone
  // topology "disk": n agents and no fixed links; who hears whom comes from the radio each step
  // (the links a receiver holds then are rows the per-link network rewrites with assign_rows)
  static Graph disk(std::int32_t n);
  static Graph grid(std::int32_t rows, std::int32_t cols);  // 4-neighbour lattice, no wrap
  // Erdős–Rényi G(n, p): each pair i < j is linked when a numpy-compatible draw from `seed` is
  // below p; redrawn (continuing the same stream) until connected, at most max_tries draws.
  static Graph erdos_renyi(std::int32_t n, double p, std::uint32_t seed, int max_tries);
  // Arbitrary weighted edges. undirected: every edge is mirrored and duplicates are an error;
  // directed: a_ij need not equal a_ji. Must be connected (directed: some agent's information
  // reaches every other agent).
  static Graph from_edges(std::int32_t n, std::span<const Edge> edges, bool directed, Topology kind);
  // Rows exactly as given, each in its own order, without the connectivity check: a part of a
  // larger graph (a rank's block and its halo, src/distributed), whose sums must run in the whole
  // graph's order. Topology custom, directed.
  static Graph from_rows(std::vector<std::int64_t> offsets, std::vector<std::int32_t> neighbours,
                         std::vector<double> weights);
  // Every directed link given (an undirected graph's two directions each), and each receiver's
  // senders kept in the order given rather than sorted: a graph read back from a run's graph.csv
  // then has the rows of the graph that wrote it (the ring's [i-1, i+1]), and loss and jitter,
  // which draw by a link's place in its row, draw the same. undirected: the caller has checked that
  // every link has its reverse of the same weight. Duplicates are an error; must be connected.
  static Graph from_links(std::int32_t n, std::span<const Edge> links, bool directed, Topology kind);

  std::int32_t agents() const { return static_cast<std::int32_t>(offsets_.size()) - 1; }
  std::int64_t edge_count() const { return static_cast<std::int64_t>(neighbours_.size()); }
  Topology topology() const { return topology_; }
  bool directed() const { return directed_; }
  bool unit_weights() const { return unit_weights_; }  // every a_ij == 1

  // CSR arrays: neighbours of i are neighbours()[offsets()[i] .. offsets()[i+1])
  std::span<const std::int64_t> offsets() const { return offsets_; }
  std::span<const std::int32_t> neighbours() const { return neighbours_; }
  std::span<const double> weights() const { return weights_; }

  // Rewrites the rows in place, keeping the allocation (topology "disk": the links a receiver holds
  // change every step). offsets: N + 1; neighbours: each row's senders in ascending order; unit
  // weights; directed (a link may work one way only).
  void assign_rows(std::span<const std::int64_t> offsets, std::span<const std::int32_t> neighbours);
  // the same, taking the rows by swap: offsets and neighbours get the old rows back (their memory
  // to fill next time), so a change of rows copies nothing
  void swap_rows(std::vector<std::int64_t>& offsets, std::vector<std::int32_t>& neighbours);
  // the rows' senders, handed over to be edited in place (the disk exchange shifts them rather than
  // copying them into a second array): the graph holds none until swap_rows gives them back
  std::vector<std::int32_t> release_neighbours() { return std::exchange(neighbours_, {}); }

  std::span<const std::int32_t> neighbours(std::int32_t i) const {  // inline: the disk looks links up per message
    const auto b = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(i)]);
    const auto e = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(i) + 1]);
    return std::span<const std::int32_t>(neighbours_).subspan(b, e - b);
  }
  std::span<const double> weights(std::int32_t i) const;
  double degree(std::int32_t i) const;  // weighted in-degree Σ_j a_ij
  double max_degree() const;
  bool regular() const;                 // every weighted degree equal
  bool symmetric() const;               // a_ij == a_ji for all i, j
  bool connected() const;               // undirected: one component; directed: a root reaches all

 private:
  // sorted_senders false: each row keeps its senders in the order of `edges` (from_links)
  Graph(std::int32_t n, std::vector<Edge> edges, bool directed, Topology kind, bool sorted_senders = true);
  static void check_links(std::int32_t n, std::span<const Edge> edges);  // GraphError for a bad index or weight
  void check_duplicates_and_connected() const;
  // a generated topology's rows, laid out directly (no edge list, no sort): unit weights, undirected
  Graph(std::vector<std::int64_t> offsets, std::vector<std::int32_t> neighbours, Topology kind);
  void check_rows() const;  // VIPRO_ASSERT the CSR invariants (debug builds)

  std::vector<std::int64_t> offsets_{0};
  std::vector<std::int32_t> neighbours_;
  std::vector<double> weights_;
  Topology topology_ = Topology::custom;
  bool directed_ = false;
  bool unit_weights_ = true;
};

}  // namespace vipro::core
