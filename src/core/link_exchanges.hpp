#pragma once
// Internal: the LinkExchange implementations (general_exchange.cpp, windowed_exchange.cpp,
// disk_exchange.cpp).

#include <memory>

#include "vipro/core/link_network.hpp"

namespace vipro::core::detail {

std::unique_ptr<LinkExchange> make_general_exchange(const LinkModel& model);
std::unique_ptr<LinkExchange> make_windowed_exchange(const LinkModel& model);
std::unique_ptr<LinkExchange> make_disk_exchange(const LinkModel& model);

}  // namespace vipro::core::detail
