#pragma once
// Seeded random numbers that match numpy.random.RandomState bit for bit.
//
// vipro never uses a global RNG: every stream is an object seeded from the scene. MT19937 is fully
// specified by the C++ standard (std::mt19937 seeded with one 32-bit value is numpy's init_genrand),
// and the double is built from two draws exactly as numpy's random_sample() does, so a scene's
// initial states are the ones `numpy.random.RandomState(seed).uniform(low, high, n)` gives.
// std::uniform_real_distribution is avoided on purpose: its output differs between standard
// libraries.

#include <cstdint>
#include <random>
#include <span>

namespace vipro::core {

class NumpyRandom {
 public:
  // seed: 0 .. 2^32 - 1 (numpy's integer seeds in that range use the same initialisation)
  explicit NumpyRandom(std::uint32_t seed) : engine_(seed) {}

  // uniform double in [0, 1) with 53 random bits, as numpy's random_sample()
  double sample() {
    const std::uint32_t a = static_cast<std::uint32_t>(engine_()) >> 5;
    const std::uint32_t b = static_cast<std::uint32_t>(engine_()) >> 6;
    return (a * 67108864.0 + b) / 9007199254740992.0;
  }

  // uniform double in [low, high), as numpy's uniform(low, high)
  double uniform(double low, double high) { return low + (high - low) * sample(); }

  // fills out with uniform(low, high) draws, in order
  void uniform(double low, double high, std::span<double> out) {
    for (double& v : out) v = uniform(low, high);
  }

 private:
  std::mt19937 engine_;
};

}  // namespace vipro::core
