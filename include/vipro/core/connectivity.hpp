#pragma once
// How connected the communication graph a step really used is: the working links, the connected
// components and the algebraic connectivity λ₂ (the second smallest eigenvalue of the Laplacian,
// 0 exactly when the graph is disconnected; it bounds how fast consensus can mix).
//
// The graph: agents i and j are joined when both directed links between them work (a neighbour
// law can count on them); unit weights. λ₂ is computed by Lanczos on the Laplacian restricted to
// the vectors orthogonal to the all-ones one, with full reorthogonalisation, for as many steps as
// it takes the smallest Ritz value θ to converge: until its residual bound β |s_m| (an eigenvalue
// lies that close to θ) is below lambda2_tolerance θ. Exact (to round-off) once the steps reach
// N - 1. When it has not converged within the step budget (lanczos_max_steps, and m² N below
// lanczos_work), λ₂ is reported as not resolved (NaN) rather than as the upper bound θ: 64 steps on
// a 70 x 70 lattice gave 1.84 λ₂ (BM_Lambda2), which an expectation "λ₂ above" would have passed.

#include <cstdint>
#include <span>
#include <vector>

#include "vipro/core/graph.hpp"

namespace vipro::core {

struct Connectivity {
  std::int64_t links = 0;       // working directed links
  std::int32_t components = 0;  // of the undirected graph of mutual working links
  double lambda2 = 0.0;         // 0 when disconnected; NaN when not asked for or not resolved
  bool lambda2_unresolved = false;  // asked for, but Lanczos did not converge within its budget
  std::int32_t lanczos_steps = 0;   // the steps it took
};

inline constexpr double lambda2_tolerance = 1e-6;
inline constexpr std::int32_t lanczos_max_steps = 400;
inline constexpr double lanczos_work = 4e8;  // m² N: the reorthogonalisation's cost, about 0.2 s
// beyond this many agents the run asks for no λ₂: a large sparse graph's λ₂ is small and crowded
// by λ₃, λ₄, ..., and the steps that would resolve it cost more than the run (BM_Lambda2: 64
// steps on 10⁵ agents take 0.5 s and give 30 λ₂)
inline constexpr std::int32_t lambda2_max_agents = 5000;
// A meter that measures again starts Lanczos from the last Ritz vector (the last graph's Fiedler
// vector: a run's graph changes by a few links between measurements, so it is close to the new
// one) plus this much of the fixed generic start, which keeps every eigenvector in the start
// (a start orthogonal to the new Fiedler vector would converge to λ₃). BM_Lambda2Changing: the
// steps it takes against a cold start on the same sequence of graphs.
inline constexpr double lanczos_warm_mix = 0.1;

// Measures one graph's working subgraphs again and again, reusing its buffers: after the first
// measurement (and the first λ₂) it allocates nothing, so a run can measure every step.
class ConnectivityMeter {
 public:
  explicit ConnectivityMeter(const Graph& graph);
  // works[e]: whether CSR link e (receiver-major, as in LinkState) works; with_lambda2: also λ₂
  Connectivity measure(std::span<const std::uint8_t> works, bool with_lambda2);
  // the same over rows that change (topology "disk": the links held now, senders ascending in every
  // row; version: LinkState::rows_version, the same while the rows are); the graph given at
  // construction is not used
  Connectivity measure(const Graph& rows, std::int64_t version, std::span<const std::uint8_t> works, bool with_lambda2);

 private:
  struct Pair {
    std::int32_t a, b;
  };
  void mutual_edges(std::span<const std::uint8_t> works);
  void mutual_edges_sorted(std::span<const std::uint8_t> works);
  std::int32_t components();
  double lambda2(std::int32_t& steps, bool& converged);
  void keep_ritz_vector(std::size_t n);  // warm_ = the basis times ritz_, the next start

  const Graph* graph_;
  std::vector<std::int64_t> back_;  // per link i <- j: the link j <- i (fixed rows)             (E)
  bool changing_rows_ = false;      // measured over changing rows: no back_, a cursor per row
  std::vector<std::int64_t> cursor_;  // changing rows: per row, where its reverse links are met  (N)
  std::int64_t rows_version_ = -1;  // of the rows last measured (changing rows)
  std::vector<Pair> edges_;
  std::vector<std::int32_t> parent_;
  std::vector<double> degree_, v_, w_, basis_, alpha_, beta_;  // basis_: the Lanczos vectors, flat
  std::vector<double> ritz_, sweep_;                            // the tridiagonal eigenvector and its solve
  std::vector<double> warm_;  // the last λ₂'s Ritz vector (N), the next Lanczos start; empty before one
  // the last measurement and the links it was of: a step whose working links are the same as the
  // last one's (the usual case once the robots settle) costs one comparison of E bytes
  std::vector<std::uint8_t> last_works_;
  Connectivity last_;
  bool last_valid_ = false, last_has_lambda2_ = false;
};

// one measurement, for callers that measure once
Connectivity connectivity(const Graph& graph, std::span<const std::uint8_t> works, bool with_lambda2);

}  // namespace vipro::core
