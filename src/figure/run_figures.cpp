// A run's figures and a check's panels as Figure descriptions: what is plotted, against what, with
// which labels and legend.
#include "vipro/figure/run_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vipro/figure/palette.hpp"

namespace vipro::figure {

Colour Style::agent(std::int32_t i, std::int32_t count) const { return agent_colour(palette, i, count); }

const char* name(Kind k) {
  switch (k) {
    case Kind::states: return "states";
    case Kind::xy: return "xy";
    case Kind::disagreement: return "disagreement";
    case Kind::gain: return "gain";
    case Kind::connectivity: return "connectivity";
    case Kind::paths: return "paths";
    case Kind::tracking: return "tracking";
  }
  return "states";
}

std::vector<Kind> kinds_of(const Series& s) {
  std::vector<Kind> out{Kind::states};
  if (!s.states_y.empty()) out.push_back(Kind::xy);
  out.push_back(Kind::disagreement);
  out.push_back(Kind::gain);
  if (s.has_connectivity) out.push_back(Kind::connectivity);
  if (s.robots > 0 && !s.robot_x.empty()) out.push_back(Kind::paths), out.push_back(Kind::tracking);
  return out;
}

namespace {

constexpr Colour physical_ink{0.85f, 0.45f, 0.05f};

std::string with_alpha_note(const Series& s) {
  return s.total_agents > s.agents ? " (the first " + std::to_string(s.agents) + " of " + std::to_string(s.total_agents) + ")"
                                   : "";
}

std::vector<double> as_doubles(const std::vector<std::int64_t>& v) { return {v.begin(), v.end()}; }

// each of `count` paths through the plane (agent-major xs, ys of n points), with a start circle and
// an end square in its colour; `name` + i labels it, "" leaves it out of the legend
void plane_paths(Panel& p, const std::vector<float>& xs, const std::vector<float>& ys, std::int32_t count, std::size_t n,
                 const Style& style, const std::string& name) {
  for (std::int32_t i = 0; i < count && n > 0; ++i) {
    Line l;
    const auto at = static_cast<std::ptrdiff_t>(static_cast<std::size_t>(i) * n);
    l.x.assign(xs.begin() + at, xs.begin() + at + static_cast<std::ptrdiff_t>(n));
    l.y.assign(ys.begin() + at, ys.begin() + at + static_cast<std::ptrdiff_t>(n));
    l.colour = style.agent(i, count);
    l.width = 1.0;
    if (!name.empty()) l.label = name + std::to_string(i);
    p.points.push_back({Point::Shape::circle, l.x.front(), l.y.front(), l.colour, true, 5.0});
    p.points.push_back({Point::Shape::square, l.x.back(), l.y.back(), l.colour, true, 5.0});
    p.lines.push_back(std::move(l));
  }
}

Figure one_panel(std::string title, Panel p) {
  Figure f;
  f.title = std::move(title);
  f.panels.push_back(std::move(p));
  return f;
}

// the agents can be told apart by colour and named in the legend: up to 20 (or the scene's
// palette's length); beyond that the colours run along a colormap or cycle
bool named_agents(std::int32_t count, const Style& style) {
  return count <= (style.palette.empty() ? max_qualitative : static_cast<std::int32_t>(style.palette.size()));
}

// what the legend says of `count` unnamed agents (or robots), and the colour bar beside it when
// their colours run along the colormap
void unnamed_agents(Panel& p, const Series& s, std::int32_t count, const std::string& what, const Style& style) {
  if (continuous_colours(style.palette, count)) {
    p.bar.colour = colormap;
    p.bar.ticks = {{0.0, "0"}, {1.0, std::to_string(count - 1)}};
    if (count > 4) p.bar.ticks.emplace_back(0.5, std::to_string((count - 1) / 2));
    p.bar.label = what + " number";
    p.legend_note = std::to_string(count) + " " + what + "s" + with_alpha_note(s) + ", coloured by number";
  } else {
    p.legend_note = std::to_string(count) + " " + what + "s" + with_alpha_note(s) + ", colours cycle";
  }
}

// one line per agent of an agent-major array; labelled "agent i" while the palette tells them apart
void agent_lines(Panel& p, const Series& s, const std::vector<float>& per_agent, std::int32_t count,
                 const std::vector<double>& xs, const Style& style, bool label, const std::string& what = "agent") {
  const std::size_t n = xs.size();
  const bool named = label && named_agents(count, style);
  for (std::int32_t i = 0; i < count; ++i) {
    Line l;
    l.x = xs;
    l.y.assign(per_agent.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(i) * n),
               per_agent.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(i + 1) * n));
    l.colour = style.agent(i, count);
    l.width = 1.0;
    if (named) l.label = what + " " + std::to_string(i);
    p.lines.push_back(std::move(l));
  }
  if (label && !named) unnamed_agents(p, s, count, what, style);
}

void verdict_marks(Panel& p, const Series& s, const std::string& hit = "first hit ", const std::string& settled = "settled ") {
  if (s.first_hit) p.marks.push_back({static_cast<double>(*s.first_hit), hit + std::to_string(*s.first_hit), good});
  if (s.settled) p.marks.push_back({static_cast<double>(*s.settled), settled + std::to_string(*s.settled), settle_ink});
}

// a round number of steps at or above v: 1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten
double round_up(double v) {
  const double decade = std::pow(10.0, std::floor(std::log10(std::max(1.0, v))));
  for (double m : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
    if (m * decade >= v) return m * decade;
  return 10.0 * decade;
}

// where a time axis ends: shortly after everything settled (the states and, with robots, the
// robots), so the activity fills the box; the whole run when something never settled or when
// little would be cut
double activity_end(const Series& s) {
  const auto total = static_cast<double>(std::max<std::int64_t>(1, s.total_steps));
  if (!s.settled) return total;
  double last = static_cast<double>(*s.settled);
  if (s.robots > 0) {
    if (!s.physical_settled) return total;
    last = std::max(last, static_cast<double>(*s.physical_settled));
  }
  const double end = round_up(std::max(10.0, 1.25 * last));
  return end >= 0.8 * total ? total : end;
}

// the note a cut time axis gets, under the legend
std::string cut_note(const Series& s) {
  return activity_end(s) < static_cast<double>(std::max<std::int64_t>(1, s.total_steps))
             ? "the run went on to step " + std::to_string(s.total_steps)
             : "";
}

void add_note(Panel& p, const std::string& note) {
  if (!note.empty()) p.legend_note = p.legend_note.empty() ? note : p.legend_note + "; " + note;
}

// the consensus figures count steps
void step_axis(Panel& p, const Series& s) {
  p.x.label = "time step k";
  p.x.lo = 0.0, p.x.hi = activity_end(s);
}

std::string tau(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

Panel states_panel(const Series& s, const std::vector<float>& states, double centre, const std::string& ylabel,
                   const Style& style, bool legend) {
  Panel p;
  step_axis(p, s);
  p.y.label = ylabel;
  if (s.threshold > 0)
    p.strips.push_back({centre - s.threshold, centre + s.threshold, {good.r, good.g, good.b, 0.22f},
                        legend ? "consensus ± τ" : ""});
  agent_lines(p, s, states, s.agents, as_doubles(s.steps), style, legend);
  if (legend && s.threshold > 0) add_note(p, "τ = " + tau(s.threshold));
  if (legend) add_note(p, cut_note(s));
  p.legend = legend;
  verdict_marks(p, s);
  return p;
}

Figure states(const Series& s, const Style& style) {
  Figure f;
  if (s.states_y.empty()) {
    f.title = s.title + ": agent states";
    f.panels.push_back(states_panel(s, s.states, s.consensus_value, "state x_i(k)", style, true));
    return f;
  }
  f.title = s.title + ": agent states, one panel per coordinate";
  f.share_x = true;
  f.panels.push_back(states_panel(s, s.states, s.consensus_value, "x_i(k)", style, true));
  f.panels.push_back(states_panel(s, s.states_y, s.consensus_value_y, "y_i(k)", style, false));
  return f;
}

Figure xy(const Series& s, const Style& style) {
  Panel p;
  p.x.label = "x_i(k)", p.y.label = "y_i(k)";
  p.equal_aspect = true;
  plane_paths(p, s.states, s.states_y, s.agents, s.steps.size(), style, "");
  p.points.push_back({Point::Shape::diamond, s.consensus_value, s.consensus_value_y, ink, false, 8.0});
  p.keys = {{"start", Point::Shape::circle, faint}, {"end", Point::Shape::square, faint},
            {"consensus value", Point::Shape::diamond, ink, false}};
  p.legend_note = std::to_string(s.agents) + " agents" + with_alpha_note(s);
  return one_panel(s.title + ": agent states in the plane", std::move(p));
}

Figure disagreement(const Series& s) {
  Panel p;
  step_axis(p, s);
  p.y.label = "δ(k), log scale";
  p.y.log = true;
  const std::vector<double> xs = as_doubles(s.steps);
  p.lines.push_back({xs, s.disagreement, blue, 1.2, false, "δ of the states"});
  if (s.threshold > 0) p.strips.push_back({s.threshold, s.threshold, bad, "τ = " + tau(s.threshold)});
  if (!s.physical_disagreement.empty()) {
    if (s.period > 0) p.x.secondary = {s.period, "robot time t (s)"};  // the robots' δ: their time along the top
    p.lines.push_back({xs, s.physical_disagreement, physical_ink, 1.2, false, "δ of the robots' positions"});
    if (s.physical_threshold > 0)
      p.lines.push_back({{xs.front(), xs.back()}, {s.physical_threshold, s.physical_threshold}, physical_ink, 0.8, true,
                         "the robots' threshold " + tau(s.physical_threshold)});
  }
  verdict_marks(p, s);
  if (s.physical_first_hit)
    p.marks.push_back({static_cast<double>(*s.physical_first_hit), "robots " + std::to_string(*s.physical_first_hit), physical_ink});
  add_note(p, cut_note(s));
  return one_panel(s.title + ": disagreement δ(k)", std::move(p));
}

Figure gain(const Series& s) {
  Panel p;
  step_axis(p, s);
  p.y.label = "a(k)";
  p.lines.push_back({as_doubles(s.steps), s.gain, blue, 1.2, false, ""});
  verdict_marks(p, s);
  add_note(p, cut_note(s));
  return one_panel(s.title + ": gain a(k)", std::move(p));
}

Figure connectivity(const Series& s) {
  Panel p;
  step_axis(p, s);
  p.x.hi = static_cast<double>(std::max<std::int64_t>(1, s.total_steps));  // a split can come at any step
  p.y.label = "λ₂(k)";
  p.y.lo = 0.0;
  double hi = 0.0;
  for (double v : s.lambda2) hi = std::max(hi, v);
  p.y.hi = hi > 0 ? 1.1 * hi : 1.0;
  p.lines.push_back({as_doubles(s.lambda2_steps), s.lambda2, blue, 1.2, false, "λ₂ of the working links"});
  if (!s.split_steps.empty()) p.rugs.push_back({as_doubles(s.split_steps), bad, "graph split"});
  return one_panel(s.title + ": algebraic connectivity of the working links", std::move(p));
}

Shape arena_outline(const Series& s) {
  Shape a;
  a.kind = Shape::Kind::polyline;
  a.xy = {s.min_x, s.min_y, s.max_x, s.min_y, s.max_x, s.max_y, s.min_x, s.max_y, s.min_x, s.min_y};
  a.fill = {0.35f, 0.35f, 0.38f, 1.0f};
  return a;
}

Figure paths(const Series& s, const Style& style) {
  Panel p;
  p.x.label = "x (m)", p.y.label = "y (m)";
  p.equal_aspect = true;
  if (s.max_x > s.min_x) p.shapes.push_back(arena_outline(s));
  for (const render::ObstacleGlyph& o : s.obstacles) {
    Shape sh;
    sh.kind = o.kind == render::ObstacleGlyph::Kind::disc      ? Shape::Kind::disc
              : o.kind == render::ObstacleGlyph::Kind::polyline ? Shape::Kind::polyline
                                                                : Shape::Kind::polygon;
    sh.xy = o.xy, sh.cx = o.cx, sh.cy = o.cy, sh.radius = o.radius;
    p.shapes.push_back(std::move(sh));
  }
  plane_paths(p, s.robot_x, s.robot_y, s.robots, s.steps.size(), style, named_agents(s.robots, style) ? "robot " : "");
  for (std::size_t i = 0; i < s.slot_x.size(); ++i)
    p.points.push_back({Point::Shape::diamond, s.slot_x[i], s.slot_y[i], ink, false, 7.0});
  p.keys = {{"start", Point::Shape::circle, faint}, {"end", Point::Shape::square, faint},
            {"last target (slot)", Point::Shape::diamond, ink, false}};
  if (!s.obstacles.empty()) p.keys.push_back({"obstacle", Point::Shape::square, {0.55f, 0.55f, 0.58f}, true, true});
  if (!named_agents(s.robots, style)) unnamed_agents(p, s, s.robots, "robot", style);
  return one_panel(s.title + ": the robots' paths", std::move(p));
}

Figure tracking(const Series& s, const Style& style) {
  Panel p;
  // the robots' figures count seconds, with the steps along the top
  p.x.label = "robot time t (s)";
  p.x.lo = 0.0, p.x.hi = activity_end(s) * s.period;
  if (s.period > 0) p.x.secondary = {1.0 / s.period, "time step k"};
  p.y.label = "|position − target| (m)";
  std::vector<double> ts;
  for (std::int64_t k : s.steps) ts.push_back(static_cast<double>(k) * s.period);
  agent_lines(p, s, s.tracking, s.robots, ts, style, true, "robot");
  add_note(p, cut_note(s));
  return one_panel(s.title + ": tracking error of each robot", std::move(p));
}

}  // namespace

Figure run_figure(Kind k, const Series& s, const Style& style) {
  switch (k) {
    case Kind::states: return states(s, style);
    case Kind::xy: return xy(s, style);
    case Kind::disagreement: return disagreement(s);
    case Kind::gain: return gain(s);
    case Kind::connectivity: return connectivity(s);
    case Kind::paths: return paths(s, style);
    case Kind::tracking: return tracking(s, style);
  }
  return states(s, style);
}

Figure check_figure(std::span<const Series> runs, const Style& style, Page& page) {
  Figure f;
  const std::size_t n = runs.size();
  // about 4:3 a grid: 4 columns for 8 scenes, 6 for 24
  const auto cols = static_cast<std::int32_t>(std::max<std::size_t>(1, std::min<std::size_t>(
      n, static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n) * 1.5))))));
  const std::size_t rows = (n + static_cast<std::size_t>(cols) - 1) / static_cast<std::size_t>(cols);
  f.columns = cols;
  f.title = std::to_string(n) + (n == 1 ? " scene" : " scenes") + ": agent states, first hit and settled";
  page.width_in = 2.6 * cols, page.height_in = 2.0 * static_cast<double>(rows) + 0.3;
  page.font_pt = 7.5;
  for (const Series& s : runs) {
    Panel p;
    p.title = s.title;
    p.x.label = "step k";
    p.x.lo = 0.0, p.x.hi = static_cast<double>(std::max<std::int64_t>(1, s.total_steps));
    if (s.threshold > 0)
      p.strips.push_back({s.consensus_value - s.threshold, s.consensus_value + s.threshold, {good.r, good.g, good.b, 0.22f}, ""});
    agent_lines(p, s, s.states, s.agents, as_doubles(s.steps), style, false);
    p.legend = false;
    verdict_marks(p, s, "hit ", "settled ");
    f.panels.push_back(std::move(p));
  }
  return f;
}

}  // namespace vipro::figure
