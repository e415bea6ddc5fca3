#pragma once
// Internal: the LinkExchange implementations (general_exchange.cpp, windowed_exchange.cpp,
// disk_exchange.cpp, disk_link_limit.cpp).

#include <cstddef>
#include <cstdint>
#include <memory>

#include "vipro/core/link_network.hpp"

namespace vipro::core::detail {

// the extra steps a message's jitter adds, from its uniform draw u: uniform on 0..jitter_max, or
// geometric (P(extra = m) ∝ (1-p) p^m, truncated at jitter_max); the general and disk exchanges'
inline std::int64_t jitter_steps(const NetworkDef& net, double u) {
  if (net.jitter == Jitter::uniform) return static_cast<std::int64_t>(u * static_cast<double>(net.jitter_max + 1));
  std::int64_t extra = 0;
  if (net.jitter == Jitter::geometric) {
    double tail = net.jitter_p;
    while (extra < net.jitter_max && u < tail) ++extra, tail *= net.jitter_p;
  }
  return extra;
}

std::unique_ptr<LinkExchange> make_general_exchange(const LinkModel& model);
std::unique_ptr<LinkExchange> make_windowed_exchange(const LinkModel& model);
std::unique_ptr<LinkExchange> make_disk_exchange(const LinkModel& model);

// a disk step's new rows, e_count links, within what memory_limit_gib allows, else LinkLimit
// before anything is changed (disk_link_limit.cpp)
void check_link_limit(const LinkModel& m, std::int64_t k, std::size_t e_count);

}  // namespace vipro::core::detail
