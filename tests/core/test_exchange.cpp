// The windowed exchange at every instruction set this machine supports, against the portable loop,
// on the same inputs: every per-link array and the loss count, after every step. (The state-level
// test in test_network.cpp holds the dispatched one against the general loop.)
#include <catch2/catch.hpp>
#include <cstring>
#include <vector>

#include "../../src/core/exchange.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro::core;

namespace {

// everything the exchange reads and writes, for n links over a history of `window` rows
struct Links {
  std::vector<std::uint64_t> queue;
  std::vector<std::int64_t> held_sent, age_sum, age_max, lost;
  std::vector<double> held, held_own;
  Links(std::size_t n, std::int32_t dims, bool own)
      : queue(n, 0), held_sent(n, 0), age_sum(n, 0), age_max(n, 0), lost(n, 0),
        held(n * static_cast<std::size_t>(dims), -1.0), held_own(own ? held.size() : 0, -1.0) {}
  detail::WindowLinks view() {
    return {queue.data(),   held_sent.data(), held.data(), held_own.empty() ? nullptr : held_own.data(),
            age_sum.data(), age_max.data(),   lost.data()};
  }
  bool operator==(const Links& o) const {
    return queue == o.queue && held_sent == o.held_sent && age_sum == o.age_sum && age_max == o.age_max &&
           lost == o.lost && same_bits(held, o.held) && same_bits(held_own, o.held_own);
  }
  static bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  }
};

}  // namespace

TEST_CASE("windowed exchange: every instruction set gives the portable loop's bits", "[network][kernel]") {
  if (!detail::window_isa_supported(1)) {
    WARN("AVX-512 F+DQ+CD is not supported here; only the portable loop runs");
    return;
  }
  NumpyRandom rng(2024);
  int configurations = 0;
  for (std::size_t n : {1, 7, 8, 9, 16, 61})
    for (bool fifo : {false, true})
      for (std::int32_t jitter_max : {0, 3, 7})
        for (int variant = 0; variant < 4; ++variant) {  // plain; per-link delays; per-link loss; D = 2 with own
          const std::int32_t dims = variant == 3 ? 2 : 1;
          const std::int32_t base = 5;
          std::vector<std::int32_t> delay, from, to;
          std::vector<double> threshold;
          std::int32_t top = base;
          for (std::size_t e = 0; e < n; ++e) {
            delay.push_back(static_cast<std::int32_t>(rng.uniform(0.0, 9.0)));
            top = std::max(top, delay.back());
            from.push_back(static_cast<std::int32_t>(rng.uniform(0.0, 40.0)));
            to.push_back(static_cast<std::int32_t>(rng.uniform(0.0, 40.0)));
            threshold.push_back(rng.uniform(0.0, 0.5) * 67108864.0);
          }
          detail::WindowStep p;
          p.seed = 99 + static_cast<std::uint64_t>(configurations);
          p.base = base;
          p.link_delay = variant == 1 ? delay.data() : nullptr;
          p.lossy = true;
          p.loss_threshold = 0.2 * 67108864.0;
          p.link_threshold = variant == 2 ? threshold.data() : nullptr;
          p.jitter_span = jitter_max + 1;
          p.fifo = fifo;
          p.window = (variant == 1 ? top : base) + jitter_max + 1;
          p.dimensions = dims;
          p.stride = 48;
          p.links = n;
          p.from = from.data();
          p.to = to.data();
          // distinct values in every row and coordinate, so a wrong row or agent shows
          std::vector<double> storage(static_cast<std::size_t>(p.window * p.stride * dims));
          for (std::size_t i = 0; i < storage.size(); ++i) storage[i] = static_cast<double>(i) + 0.5;
          p.history = storage.data();
          p.row_size = p.stride * dims;
          Links portable(n, dims, variant == 3), vector(n, dims, variant == 3);
          INFO("links " << n << ", fifo " << fifo << ", jitter_max " << jitter_max << ", variant " << variant);
          bool same = true;
          std::int64_t lost = 0;
          for (std::int64_t k = 0; k < 200 && same; ++k) {
            p.k = k;
            const std::int64_t a = detail::window_exchange(0, p, portable.view());
            const std::int64_t b = detail::window_exchange(1, p, vector.view());
            same = a == b && portable == vector;
            lost += a;
          }
          CHECK(same);
          CHECK(lost > 0);
          ++configurations;
        }
  CHECK(configurations == 144);
}
