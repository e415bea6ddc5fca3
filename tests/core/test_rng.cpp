// numpy.random.RandomState(seed).uniform(...) reproduced bit for bit. The expected values were
// printed by numpy 1.24 (repr, i.e. round-trip exact).
#include <catch2/catch.hpp>
#include <vector>
#include <random>

#include "vipro/core/rng.hpp"

using vipro::core::NumpyRandom;

TEST_CASE("seed 42 gives numpy's random_sample stream", "[rng]") {
  NumpyRandom r(42);
  const double expected[] = {0.3745401188473625, 0.9507143064099162, 0.7319939418114051,
                             0.5986584841970366, 0.15601864044243652};
  for (double e : expected) CHECK(r.sample() == e);
}

TEST_CASE("uniform(low, high) matches numpy for the paper's seed and range", "[rng]") {
  NumpyRandom r(302);
  std::vector<double> x(6);
  r.uniform(-5.0, 5.0, x);
  const std::vector<double> expected{1.3628121215540805, 3.2504234114756407, -1.5835526557375,
                                     2.3963925618910054, -0.3084311365688963, 0.4279063353752637};
  CHECK(x == expected);
}

TEST_CASE("the largest 32-bit seed and a 2-D draw match numpy", "[rng]") {
  NumpyRandom big(4294967295u);
  CHECK(big.uniform(-1.0, 1.0) == -0.8047359420119724);
  CHECK(big.uniform(-1.0, 1.0) == 0.8247656906052436);
  CHECK(big.uniform(-1.0, 1.0) == 0.5780706037032799);
  // numpy: RandomState(7).uniform(10, 20, (3, 2)).ravel(), row-major
  NumpyRandom r(7);
  std::vector<double> xy(6);
  r.uniform(10.0, 20.0, xy);
  const std::vector<double> expected{10.763082893739572, 17.799187922401146, 14.384092314408935,
                                     17.234651778309413, 19.779895119966028, 15.384958704104337};
  CHECK(xy == expected);
}

TEST_CASE("two generators with one seed give one stream, another seed another", "[rng]") {
  NumpyRandom a(5), b(5), c(6);
  for (int i = 0; i < 1000; ++i) {
    const double va = a.sample();
    REQUIRE(va == b.sample());
    REQUIRE(va >= 0.0);
    REQUIRE(va < 1.0);
  }
  NumpyRandom a2(5);
  CHECK(a2.sample() != c.sample());
}

TEST_CASE("NumpyRandom's engine gives std::mt19937's outputs, through its first 227 twisted one by one and past them", "[rng]") {
  for (std::uint32_t seed : {0u, 1u, 5u, 302u, 4294967295u}) {
    NumpyRandom lazy(seed);
    std::mt19937 whole(seed);
    for (int k = 0; k < 1500; ++k) {
      CAPTURE(seed, k);
      REQUIRE(lazy.next() == static_cast<std::uint32_t>(whole()));
    }
  }
}
