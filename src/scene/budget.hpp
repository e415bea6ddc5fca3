#pragma once
// Internal: what a run will take, estimated from the scene before anything is allocated or
// written, so that a run that would not fit is refused at its scene position instead of failing
// half-way. The delay history's size is the core's own formula (core::History::bytes).

#include <cstdint>
#include <string>

namespace vipro::scene::detail {

struct MemoryNeed {
  double agents = 0.0;
  std::int32_t dimensions = 1;
  std::int32_t history_depth = 0;  // H
  double links = 0.0;              // directed links of the graph, with its build lists
  double link_window = 0.0;        // per-link network: the exchange's window (H + 1), 0 without
  double reader_bytes = 0.0;       // what the edges file's reader holds while the graph is built
};
// bytes: the history, three more copies of x(0), the graph, and per link the network's state
double memory_bytes(const MemoryNeed& need);
double gib(double bytes);

struct OutputNeed {
  std::int64_t steps = 0, every = 1;      // output.every
  double agents = 0.0;
  std::int32_t dimensions = 1;
  bool states = false, robots = false;    // states.csv; robots.csv (physics on)
  bool network = false;                   // network.csv (a radio or link_timeout)
  bool messages = false;                  // messages.csv (output.messages on a per-link network)
  bool placed = false;                    // its rows carry the radio's positions
  double links = 0.0;                     // directed links: one message each per step, at most
  bool frames = false;                    // render.frames (render on)
  std::int64_t frame_every = 1;
  std::int32_t width = 0, height = 0;
};
struct OutputEstimate {
  double bytes = 0.0;
  std::string largest;  // the file or folder that takes most of it
};
OutputEstimate output_bytes(const OutputNeed& need);

}  // namespace vipro::scene::detail
