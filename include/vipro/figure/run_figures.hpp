#pragma once
// The figures of a run (states, xy, disagreement, gain, connectivity, paths, tracking) and of a
// check (one panel per scene), built from Series as Figure descriptions for draw.hpp.

#include <span>
#include <string>
#include <vector>

#include "vipro/figure/draw.hpp"
#include "vipro/figure/figure.hpp"
#include "vipro/figure/series.hpp"

namespace vipro::figure {

struct Style {
  std::vector<Colour> palette;  // the agents' colours, cycled; empty: sized to the count (palette.hpp)
  Colour agent(std::int32_t i, std::int32_t count = 10) const;  // agent i of `count`
};

enum class Kind { states, xy, disagreement, gain, connectivity, paths, tracking };
inline constexpr Kind all_kinds[] = {Kind::states, Kind::xy, Kind::disagreement, Kind::gain,
                                     Kind::connectivity, Kind::paths, Kind::tracking};
const char* name(Kind k);  // the file's stem: "states", "xy", ...
// the figures a run has: xy for 2-D states, connectivity with a radio or link_timeout, paths and
// tracking with robots
std::vector<Kind> kinds_of(const Series& s);

Figure run_figure(Kind k, const Series& s, const Style& style);

// one panel per run, laid out to stay readable from 1 to dozens of scenes; `page` is sized to hold
// them (about 2.6 x 2 in a panel)
Figure check_figure(std::span<const Series> runs, const Style& style, Page& page);

}  // namespace vipro::figure
