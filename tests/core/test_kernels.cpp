// The ring kernel at every instruction set this machine supports, against a plain scalar loop, for
// ring sizes that exercise the scalar head, the vector loop and the tail, in place and not.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <vector>

#include "../../src/core/kernels.hpp"
#include "vipro/core/rng.hpp"

using namespace vipro::core;

namespace {

// rows as the state lays them out: 64-byte aligned, padded
struct Rows {
  std::vector<double> storage;
  double* cur;
  double* del;
  double* out;
  Rows(std::int64_t n, std::uint32_t seed) : storage(static_cast<std::size_t>(3 * (n + 24) + 8)) {
    double* base = storage.data();
    while (reinterpret_cast<std::uintptr_t>(base) % 64 != 0) ++base;
    const std::int64_t stride = (n + 7) / 8 * 8 + 8;
    cur = base;
    del = base + stride;
    out = base + 2 * stride;
    NumpyRandom rng(seed);
    for (std::int64_t i = 0; i < n; ++i) {
      cur[i] = rng.uniform(-3.0, 3.0);
      del[i] = rng.uniform(-3.0, 3.0);
    }
  }
};

std::vector<double> reference(UpdateRule rule, const double* cur, const double* del, std::int64_t n, double a) {
  std::vector<double> out(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    const double l = del[(i + n - 1) % n], r = del[(i + 1) % n];
    const double self = rule == UpdateRule::neighbor ? cur[i] : del[i];
    out[static_cast<std::size_t>(i)] = cur[i] + a * ((l - self) + (r - self));
  }
  return out;
}

bool same(const std::vector<double>& want, const double* got) {
  return std::memcmp(want.data(), got, want.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("ring kernel: every instruction set, every size, separate and aliased rows", "[kernel]") {
  for (detail::Isa isa : detail::all_isas) {
    if (!detail::isa_supported(isa)) {
      WARN("instruction set " << detail::isa_name(isa) << " is not supported here; not tested");
      continue;
    }
    for (UpdateRule rule : {UpdateRule::neighbor, UpdateRule::full})
      for (std::int64_t n : {3, 4, 5, 7, 8, 9, 10, 15, 16, 17, 18, 23, 24, 25, 31, 64, 65, 100, 1000, 1027}) {
        INFO(detail::isa_name(isa) << ", n " << n << ", rule " << (rule == UpdateRule::neighbor ? "neighbor" : "full"));
        Rows r(n, static_cast<std::uint32_t>(n));
        const double a = 0.11;
        // separate rows
        auto want = reference(rule, r.cur, r.del, n, a);
        auto got = detail::ring_kernel(isa, rule)(r.cur, r.del, r.out, n, a);
        CHECK(same(want, r.out));
        double lo = want[0], hi = want[0];
        for (double v : want) lo = std::fmin(lo, v), hi = std::fmax(hi, v);
        CHECK(got.lo == lo);
        CHECK(got.hi == hi);
        CHECK(got.finite);
        // in place over x(k - d), as the history does once k >= d
        want = reference(rule, r.cur, r.del, n, a);
        detail::ring_kernel(isa, rule)(r.cur, r.del, r.del, n, a);
        CHECK(same(want, r.del));
        // d = 0: cur, del and out are one row
        want = reference(rule, r.cur, r.cur, n, a);
        detail::ring_kernel(isa, rule)(r.cur, r.cur, r.cur, n, a);
        CHECK(same(want, r.cur));
      }
  }
}

TEST_CASE("ring kernel: an infinite or NaN value anywhere in the row is reported", "[kernel]") {
  for (detail::Isa isa : detail::all_isas) {
    if (!detail::isa_supported(isa)) continue;
    for (std::int64_t where : {0, 3, 9, 20, 40}) {
      Rows r(41, 5);
      r.del[where] = std::numeric_limits<double>::quiet_NaN();
      INFO(detail::isa_name(isa) << ", NaN at " << where);
      CHECK_FALSE(detail::ring_kernel(isa, UpdateRule::neighbor)(r.cur, r.del, r.out, 41, 0.1).finite);
    }
  }
}
