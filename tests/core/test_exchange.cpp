// The windowed exchange at every instruction set this machine supports, against the portable loop,
// on the same inputs: every per-link array and the loss count, after every step. (The state-level
// test in test_network.cpp holds the dispatched one against the general loop.)
#include <catch2/catch.hpp>
#include <cstring>
#include <vector>

#include "../../src/core/exchange/window_dispatch.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro::core;

namespace {

// everything the exchange reads and writes, for n links over a history of `window` rows
struct Links {
  std::vector<std::uint64_t> queue, chain, blocked;
  std::vector<std::int64_t> held_sent, age_sum, age_max, lost;
  std::vector<double> held, held_own;
  Links(std::size_t n, std::int32_t dims, bool own, bool gilbert, bool radio)
      : queue(n, 0), chain(gilbert ? n : 0, 0), blocked(radio ? n : 0, 0), held_sent(n, 0), age_sum(n, 0), age_max(n, 0), lost(n, 0),
        held(n * static_cast<std::size_t>(dims), -1.0), held_own(own ? held.size() : 0, -1.0) {}
  detail::WindowLinks view() {
    return {queue.data(),   held_sent.data(), held.data(), held_own.empty() ? nullptr : held_own.data(),
            age_sum.data(), age_max.data(),   lost.data(), chain.empty() ? nullptr : chain.data(),
            blocked.empty() ? nullptr : blocked.data()};
  }
  bool operator==(const Links& o) const {
    return queue == o.queue && chain == o.chain && held_sent == o.held_sent && age_sum == o.age_sum &&
           age_max == o.age_max && lost == o.lost && same_bits(held, o.held) && same_bits(held_own, o.held_own);
  }
  static bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  }
};

}  // namespace

TEST_CASE("windowed exchange: every instruction set gives the portable loop's bits", "[network][kernel]") {
  std::vector<detail::Isa> isas;
  for (detail::Isa isa : {detail::Isa::avx2, detail::Isa::avx512})
    if (detail::isa_supported(isa)) isas.push_back(isa);
    else WARN("instruction set " << detail::isa_name(isa) << " is not supported here; not tested");
  if (isas.empty()) return;
  NumpyRandom rng(2024);
  int configurations = 0;
  for (std::size_t n : {1, 7, 8, 9, 16, 61})
    for (bool fifo : {false, true})
      for (std::int32_t jitter_max : {0, 3, 7})
        for (int variant = 0; variant < 8; ++variant) {
          // plain; per-link delays; per-link loss; D = 2 with own; geometric jitter; Gilbert–Elliott
          // loss with per-link delays; a radio's verdicts with per-link delays; the same without loss
          const std::int32_t dims = variant == 3 ? 2 : 1;
          const bool gilbert = variant == 5, radio = variant >= 6;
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
          p.link_delay = variant == 1 || gilbert || radio ? delay.data() : nullptr;
          p.lossy = variant != 7;
          p.loss_threshold = 0.2 * 67108864.0;
          p.link_threshold = variant == 2 ? threshold.data() : nullptr;
          p.jitter_span = jitter_max + 1;
          std::vector<double> tail;  // geometric, p = 0.6
          for (double t = 0.6; tail.size() < static_cast<std::size_t>(jitter_max); t *= 0.6) tail.push_back(t);
          if (variant == 4) p.geometric_tail = tail.data();
          if (gilbert) {  // long bursts, so that the state at the send step matters
            p.gilbert = true;
            p.good_to_bad = 0.1;
            p.bad_to_good = 0.2;
            p.threshold_good = 0.02 * 67108864.0;
            p.threshold_bad = 0.7 * 67108864.0;
          }
          p.fifo = fifo;
          p.window = (p.link_delay ? top : base) + jitter_max + 1;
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
          for (detail::Isa isa : isas) {
            Links portable(n, dims, variant == 3, gilbert, radio), vector(n, dims, variant == 3, gilbert, radio);
            INFO(detail::isa_name(isa) << ", links " << n << ", fifo " << fifo << ", jitter_max " << jitter_max
                        << ", variant " << variant);
            bool same = true;
            std::int64_t lost = 0;
            for (std::int64_t k = 0; k < 200 && same; ++k) {
              p.k = k;
              for (std::size_t e = 0; e < portable.blocked.size(); ++e)  // the radio blocks about 30%
                portable.blocked[e] = vector.blocked[e] = portable.blocked[e] << 1 | (rng.uniform(0.0, 1.0) < 0.3 ? 1 : 0);
              const std::int64_t a = detail::window_exchange(detail::Isa::portable, p, portable.view());
              const std::int64_t b = detail::window_exchange(isa, p, vector.view());
              same = a == b && portable == vector;
              lost += a;
            }
            CHECK(same);
            CHECK(lost > 0);
          }
          ++configurations;
        }
  CHECK(configurations == 288);
}

TEST_CASE("windowed exchange: every instruction set draws the same jitter at the step boundaries", "[network][kernel]") {
  // u = (bits >> 11) 2^-53; the extra steps floor(u * span) change where u * span crosses an integer,
  // so the draws on either side of each crossing, and the extremes, tell a conversion that is off
  // by one bit anywhere in the 53
  std::vector<std::uint64_t> draws = {0, ~std::uint64_t{0}, std::uint64_t{1} << 63, (std::uint64_t{1} << 11) - 1};
  for (std::int32_t span = 2; span <= 8; ++span)
    for (std::int32_t m = 1; m < span; ++m) {
      const std::uint64_t x = ((std::uint64_t{1} << 53) * static_cast<std::uint64_t>(m) + static_cast<std::uint64_t>(span) - 1) /
                              static_cast<std::uint64_t>(span);  // the first x with x * span >= m 2^53
      for (std::uint64_t near : {x - 2, x - 1, x, x + 1}) draws.push_back(near << 11 | 0x5A5);
    }
  NumpyRandom rng(5);
  for (int i = 0; i < 2000; ++i)
    draws.push_back(static_cast<std::uint64_t>(rng.uniform(0.0, 1.0) * 0x1.0p53) << 11 | static_cast<std::uint64_t>(i));
  for (detail::Isa isa : {detail::Isa::avx2, detail::Isa::avx512}) {
    if (!detail::isa_supported(isa)) continue;
    int wrong = 0;
    for (std::int32_t span = 1; span <= 8; ++span)
      for (std::uint64_t bits : draws) {
        const std::int64_t want = detail::window_jitter(detail::Isa::portable, bits, span), got = detail::window_jitter(isa, bits, span);
        wrong += got != want;
        if (got < 0 || got >= span) ++wrong;
      }
    INFO(detail::isa_name(isa));
    CHECK(wrong == 0);
  }
}
