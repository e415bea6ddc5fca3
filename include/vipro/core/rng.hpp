#pragma once
// Seeded random numbers that match numpy.random.RandomState bit for bit.
//
// vipro never uses a global RNG: every stream is an object seeded from the scene. MT19937 is fully
// specified by the C++ standard (std::mt19937 seeded with one 32-bit value is numpy's init_genrand),
// and the double is built from two draws exactly as numpy's random_sample() does, so a scene's
// initial states are the ones `numpy.random.RandomState(seed).uniform(low, high, n)` gives.
// std::uniform_real_distribution is avoided on purpose: its output differs between standard
// libraries.

#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <span>

namespace vipro::core {

class NumpyRandom {
 public:
  // seed: 0 .. 2^32 - 1 (numpy's integer seeds in that range use the same initialisation)
  explicit NumpyRandom(std::uint32_t seed) : seed_(seed) { words_[0] = seed; }

  // uniform double in [0, 1) with 53 random bits, as numpy's random_sample()
  double sample() {
    const std::uint32_t a = next() >> 5;
    const std::uint32_t b = next() >> 6;
    return (a * 67108864.0 + b) / 9007199254740992.0;
  }

  // uniform double in [low, high), as numpy's uniform(low, high)
  double uniform(double low, double high) { return low + (high - low) * sample(); }

  // fills out with uniform(low, high) draws, in order
  void uniform(double low, double high, std::span<double> out) {
    for (double& v : out) v = uniform(low, high);
  }

  // the engine's next 32-bit output: std::mt19937's (tested against it)
  std::uint32_t next() {
    if (drawn_ < front) return temper(front_word(drawn_++));
    if (!engine_) {
      engine_.emplace(seed_);
      engine_->discard(front);
    }
    return static_cast<std::uint32_t>((*engine_)());
  }

 private:
  // MT19937's first 227 outputs, twisted one at a time: output k needs only the seed's words k,
  // k + 1 and k + 397, so a scene's six initial states (12 outputs) seed 409 words and twist 12
  // instead of seeding 624 and twisting 624 (a sweep draws x(0) once a run: the paper's 10 000
  // runs spent 4.6 % of their time in std::mt19937's twist). Past them, the whole engine.
  static constexpr int words = 624, shift = 397, front = words - shift;
  std::uint32_t front_word(int k) {
    for (; seeded_ <= k + shift; ++seeded_) {
      const std::uint32_t prev = words_[static_cast<std::size_t>(seeded_ - 1)];
      words_[static_cast<std::size_t>(seeded_)] = 1812433253u * (prev ^ (prev >> 30)) + static_cast<std::uint32_t>(seeded_);
    }
    const auto at = [&](int i) { return words_[static_cast<std::size_t>(i)]; };
    const std::uint32_t y = (at(k) & 0x80000000u) | (at(k + 1) & 0x7fffffffu);
    return at(k + shift) ^ (y >> 1) ^ ((y & 1u) != 0 ? 0x9908b0dfu : 0u);
  }
  static std::uint32_t temper(std::uint32_t z) {
    z ^= z >> 11;
    z ^= (z << 7) & 0x9d2c5680u;
    z ^= (z << 15) & 0xefc60000u;
    return z ^ (z >> 18);
  }
  std::uint32_t seed_;
  std::array<std::uint32_t, words> words_{};  // the seed's words 0 .. seeded_ - 1 (0 past them)
  int seeded_ = 1;
  int drawn_ = 0;
  std::optional<std::mt19937> engine_;
};

}  // namespace vipro::core
