#pragma once
// Counter-based random draws: a pure function of (seed, link, step, stream), so a run gives the
// same bits whatever the order links and steps are evaluated in, on every thread count and machine.
// vipro never keeps a random generator's state for the network. The draw is SplitMix64's finaliser
// (src/core/counter.hpp); each use has a stream number of its own, named here.

#include <cstdint>

namespace vipro::core {

// the streams: one per kind of draw, so two uses never share bits
enum class Stream : std::uint64_t {
  message = 1,     // a message's loss and jitter (one draw: low bits loss, high bits jitter)
  chain = 3,       // the Gilbert–Elliott chain's move at a send
  link_delay = 7,  // a link's base delay drawn from [delay_min, delay_max] (step 0)
  sensing = 11,    // a robot's position and heading measurement noise ([sensing])
  odometry = 13,   // a robot's odometry drift, a random walk
  wheel = 17,      // a wheel's actuation noise, per Box2D step
  radio = 19,      // a message's shadowing on a radio link ([network.radio])
  start = 23,      // a robot's initial state redrawn off an obstacle (robots.start = "free")
};

// 64 random bits, or a double in [0, 1) with 53 of them
std::uint64_t counter_bits(std::uint64_t seed, std::uint64_t link, std::uint64_t step, Stream stream);
double counter_uniform(std::uint64_t seed, std::uint64_t link, std::uint64_t step, Stream stream);
// a standard normal draw (Box–Muller on the uniforms of indices 2·index and 2·index + 1)
double counter_normal(std::uint64_t seed, std::uint64_t index, std::uint64_t step, Stream stream);

}  // namespace vipro::core
