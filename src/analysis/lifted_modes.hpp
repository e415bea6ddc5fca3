#pragma once
// Internal: the eigenvalues of a delay system's lifted matrix, grouped by multiplicity, slowest
// first, one of each complex-conjugate pair.

#include <optional>
#include <vector>

#include "delay_system.hpp"

namespace vipro::analysis::detail {

struct Root {
  cd z;                        // Im z >= 0
  std::int32_t multiplicity = 1;
  bool pair = false;           // z and its conjugate (Im z > 0)
};

// from the dense lifted matrix (at most a few thousand rows)
std::vector<Root> lifted_roots(const DelaySystem& sys);
// the same grouping for roots found otherwise (every root, conjugates included)
std::vector<Root> group_roots(std::vector<cd> all);

// true when the mode's eigenvectors move every agent alike: it never shows in δ
bool consensus_only(const Eigen::MatrixXcd& v);

// the slowest root whose mode carries disagreement (roots grouped, slowest first); none if no mode does
std::optional<Root> slowest_disagreement(const DelaySystem& sys, const std::vector<Root>& roots);

}  // namespace vipro::analysis::detail
