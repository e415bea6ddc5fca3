#include "vipro/render/compose.hpp"

#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vipro::render {

using namespace detail;

namespace {

// Where the parts of a frame go, from its size: the arena on the left, the side panel (inset
// plot, caption, legend) on the right, all in units of u = height / 720.
struct FrameLayout {
  float width, u, panel_left, inset_top, inset_bottom, caption_top;
  FrameLayout(std::int32_t w, std::int32_t height)
      : width(static_cast<float>(w)), u(static_cast<float>(height) / 720.0f), panel_left(0.655f * static_cast<float>(w)),
        inset_top(86 * u), inset_bottom(0.62f * static_cast<float>(height)), caption_top(inset_bottom + 62 * u) {}
};

}  // namespace

Axes frame_arena(const FrameSnapshot& s, std::int32_t width, std::int32_t height) {
  const FrameLayout layout(width, height);
  const float u = layout.u;
  const float left = 12 * u, top = 48 * u, right = layout.panel_left, bottom = static_cast<float>(height) - 12 * u;
  // uniform scale: the arena keeps its shape, centred in the box
  const double w = s.max_x - s.min_x, h = s.max_y - s.min_y;
  const double scale = std::min((right - left) / w, (bottom - top) / h);
  const double cx = (left + right) / 2.0, cy = (top + bottom) / 2.0;
  Axes a;
  a.left = static_cast<float>(cx - w * scale / 2), a.right = static_cast<float>(cx + w * scale / 2);
  a.top = static_cast<float>(cy - h * scale / 2), a.bottom = static_cast<float>(cy + h * scale / 2);
  a.x_lo = s.min_x, a.x_hi = s.max_x, a.y_lo = s.min_y, a.y_hi = s.max_y;
  return a;
}

namespace {

// metric grid, walls and a scale bar (the floor is the background: a full-arena quad would cost a
// third of the frame's shading time on llvmpipe)
void draw_arena(const FrameSnapshot& s, const Axes& a, float u, DrawList& d) {
  const double ppm = (a.right - a.left) / (a.x_hi - a.x_lo);  // pixels per metre
  auto X = [&](double x) { return a.px(x); };
  auto Y = [&](double y) { return a.py(y); };
  const auto gx = nice_ticks(s.min_x, s.max_x, 12);
  const double grid_step = gx.size() > 1 ? gx[1] - gx[0] : 1.0;
  for (double x : gx) d.line(X(x), a.top, X(x), a.bottom, 1.0f * u, grid_ink);
  for (double y = std::ceil(s.min_y / grid_step) * grid_step; y <= s.max_y; y += grid_step)
    d.line(a.left, Y(y), a.right, Y(y), 1.0f * u, grid_ink);
  for (int k = 0; k < 4; ++k) {
    const float xs[5] = {a.left, a.right, a.right, a.left, a.left}, ys[5] = {a.top, a.top, a.bottom, a.bottom, a.top};
    d.line(xs[k], ys[k], xs[k + 1], ys[k + 1], 3.0f * u, {0.35f, 0.35f, 0.38f, 1});
  }
  // scale bar: one grid step
  {
    const float x0 = a.left + 14 * u, y0 = a.bottom - 14 * u, len = static_cast<float>(grid_step * ppm);
    d.rect(x0 + len / 2, y0, len / 2, 2.5f * u, 0, ink);
    d.text(x0 + len / 2, y0 - 7 * u, tick_label(grid_step, grid_step) + " m", 13.0f * u, ink, 0.5f);
  }
  // coordinates (m) at the grid lines, inside the top and left edges: x along the top, y down the
  // left side, clear of the corner they share and of the scale bar in the bottom-left corner
  const Rgba coordinate_ink{0.55f, 0.55f, 0.58f, 1};
  const float label = 11.0f * u;
  for (double x : gx)
    if (X(x) > a.left + 30 * u && X(x) < a.right - 12 * u)
      d.text(X(x), a.top + 14 * u, tick_label(x, grid_step), label, coordinate_ink, 0.5f);
  for (double y = std::ceil(s.min_y / grid_step) * grid_step; y <= s.max_y; y += grid_step)
    if (Y(y) > a.top + 26 * u && Y(y) < a.bottom - 40 * u)
      d.text(a.left + 5 * u, Y(y) + 4 * u, tick_label(y, grid_step), label, coordinate_ink, 0.0f);
}

// the static obstacles: filled grey, outlined darker
void draw_obstacles(const FrameSnapshot& s, const Axes& a, float u, DrawList& d) {
  const double ppm = (a.right - a.left) / (a.x_hi - a.x_lo);
  const Rgba fill{0.62f, 0.62f, 0.66f, 1}, edge{0.30f, 0.30f, 0.34f, 1};
  for (const ObstacleGlyph& o : s.obstacles) {
    if (o.kind == ObstacleGlyph::Kind::disc) {
      const float r = static_cast<float>(o.radius * ppm);
      d.disc(a.px(o.cx), a.py(o.cy), r, edge);
      d.disc(a.px(o.cx), a.py(o.cy), std::max(0.0f, r - 1.5f * u), fill);
      continue;
    }
    std::vector<float> px;
    for (std::size_t k = 0; k + 1 < o.xy.size(); k += 2) px.push_back(a.px(o.xy[k])), px.push_back(a.py(o.xy[k + 1]));
    const std::size_t n = px.size() / 2;
    if (o.kind == ObstacleGlyph::Kind::polygon) {
      for (std::size_t k = 1; k + 1 < n; ++k)
        d.triangle(px[0], px[1], px[2 * k], px[2 * k + 1], px[2 * k + 2], px[2 * k + 3], fill);
      px.push_back(px[0]), px.push_back(px[1]);  // closed outline
      d.polyline(px.data(), n + 1, 1.5f * u, edge);
    } else {
      d.polyline(px.data(), n, std::max(3.0f * u, static_cast<float>(0.03 * ppm)), edge);
    }
  }
}

// the communication graph, with the values in flight along it
void draw_links(const FrameSnapshot& s, const RenderDef& def, const Axes& a, float u, DrawList& d) {
  auto X = [&](double x) { return a.px(x); };
  auto Y = [&](double y) { return a.py(y); };
  for (std::size_t e = 0; e < s.edges.size(); ++e) {
    const auto [i, j] = s.edges[e];
    const RobotGlyph& p = s.robots[static_cast<std::size_t>(i)];
    const RobotGlyph& q = s.robots[static_cast<std::size_t>(j)];
    if (s.edge_working.empty() || s.edge_working[e]) {
      d.line(X(p.x), Y(p.y), X(q.x), Y(q.y), 1.3f * u, {0.40f, 0.40f, 0.46f, 0.5f});
      continue;
    }
    // out of the radio's reach: faint and dashed, 6 px on, 6 off
    const float x0 = X(p.x), y0 = Y(p.y), dx = X(q.x) - x0, dy = Y(q.y) - y0;
    const float len = std::sqrt(dx * dx + dy * dy), dash = 6.0f * u;
    for (float t = 0.0f; t < len; t += 2.0f * dash) {
      const float from = t / len, to = std::min(t + dash, len) / len;
      d.line(x0 + from * dx, y0 + from * dy, x0 + to * dx, y0 + to * dy, 1.0f * u, {0.40f, 0.40f, 0.46f, 0.22f});
    }
  }
  if (s.range_robot >= 0 && static_cast<std::size_t>(s.range_robot) < s.robots.size()) {  // who it can hear
    const RobotGlyph& r = s.robots[static_cast<std::size_t>(s.range_robot)];
    const double ppm = (a.right - a.left) / (a.x_hi - a.x_lo);
    d.ring(X(r.x), Y(r.y), static_cast<float>(s.radio_range * ppm), 1.2f * u,
           with_alpha(agent_colour(def, s.range_robot, static_cast<std::int32_t>(s.robots.size())), 0.6f));
  }
  for (const Message& m : s.messages) {
    const RobotGlyph& p = s.robots[static_cast<std::size_t>(m.from)];
    const RobotGlyph& q = s.robots[static_cast<std::size_t>(m.to)];
    const double x = p.x + (q.x - p.x) * m.progress, y = p.y + (q.y - p.y) * m.progress;
    d.disc(X(x), Y(y), 2.6f * u, with_alpha(agent_colour(def, m.from, static_cast<std::int32_t>(s.robots.size())), 0.85f));
  }
  for (const Message& m : s.lost) {  // a cross in the sender's colour where the lost value would be
    const RobotGlyph& p = s.robots[static_cast<std::size_t>(m.from)];
    const RobotGlyph& q = s.robots[static_cast<std::size_t>(m.to)];
    const float x = X(p.x + (q.x - p.x) * m.progress), y = Y(p.y + (q.y - p.y) * m.progress), r = 3.2f * u;
    const Rgba c = with_alpha(agent_colour(def, m.from, static_cast<std::int32_t>(s.robots.size())), 0.9f);
    d.line(x - r, y - r, x + r, y + r, 1.4f * u, c);
    d.line(x - r, y + r, x + r, y - r, 1.4f * u, c);
  }
}

// trails, ghosts (the stale positions the others are using), targets, then the robots
void draw_robots(const FrameSnapshot& s, const RenderDef& def, const Axes& a, float u, DrawList& d) {
  const double ppm = (a.right - a.left) / (a.x_hi - a.x_lo);
  auto X = [&](double x) { return a.px(x); };
  auto Y = [&](double y) { return a.py(y); };
  const std::size_t n = s.robots.size();
  const float body_px = static_cast<float>((s.shape.disc ? 2 * s.shape.radius : s.shape.width) * ppm);
  // trails, ghosts (the stale positions the others are using), targets
  for (std::size_t i = 0; i < n; ++i) {
    const Rgb c = agent_colour(def, static_cast<std::int32_t>(i), static_cast<std::int32_t>(s.robots.size()));
    if (s.trail_length > 1) {
      std::vector<float> pts;
      const float* t = s.trail.data() + i * static_cast<std::size_t>(s.trail_length) * 2;
      for (std::int32_t k = 0; k < s.trail_length; ++k) {
        pts.push_back(X(t[2 * k]));
        pts.push_back(Y(t[2 * k + 1]));
      }
      d.polyline(pts.data(), pts.size() / 2, 1.6f * u, with_alpha(c, 0.35f));
    }
    const RobotGlyph& r = s.robots[i];
    if (!r.route.empty()) {  // the planned path: from the robot through its waypoints
      std::vector<float> pts{X(r.x), Y(r.y)};
      for (std::size_t k = 0; k + 1 < r.route.size(); k += 2) pts.push_back(X(r.route[k])), pts.push_back(Y(r.route[k + 1]));
      d.polyline(pts.data(), pts.size() / 2, 1.0f * u, with_alpha(c, 0.55f));
    }
    d.disc(X(r.ghost_x), Y(r.ghost_y), std::max(3.0f * u, 0.45f * body_px), with_alpha(c, 0.22f));
    d.ring(X(r.target_x), Y(r.target_y), std::max(3.0f * u, 0.35f * body_px), 1.5f * u, with_alpha(c, 0.9f));
  }
  // robots: chassis, wheels, heading
  for (std::size_t i = 0; i < n; ++i) {
    const RobotGlyph& r = s.robots[i];
    const Rgb c = agent_colour(def, static_cast<std::int32_t>(i), static_cast<std::int32_t>(s.robots.size()));
    const float cx = X(r.x), cy = Y(r.y), th = static_cast<float>(r.theta);
    const float ct = std::cos(th), st = std::sin(th);
    const float hl = static_cast<float>((s.shape.disc ? s.shape.radius : s.shape.length / 2) * ppm);
    const float hw = static_cast<float>((s.shape.disc ? s.shape.radius : s.shape.width / 2) * ppm);
    const float wb = static_cast<float>(s.shape.wheel_base / 2 * ppm);
    for (float side : {1.0f, -1.0f})  // wheels: across the heading, world (−sin, cos) · side · b/2
      d.rect(cx - st * side * wb, cy - ct * side * wb, std::max(1.5f, 0.45f * hl), std::max(1.0f, 0.18f * hw), th,
             {0.12f, 0.12f, 0.14f, 1});
    if (s.shape.disc)
      d.disc(cx, cy, hw, with_alpha(c, 1.0f));
    else
      d.rect(cx, cy, hl, hw, th, with_alpha(c, 1.0f));
    d.line(cx, cy, cx + ct * hl * 0.95f, cy - st * hl * 0.95f, std::max(1.2f, 0.25f * hw), {1, 1, 1, 0.9f});
  }
  // numbers beside the robots (up to 64 of them: beyond, they would only cover the arena), and a
  // red ring around a stuck one
  const float reach = static_cast<float>((s.shape.disc ? s.shape.radius : std::hypot(s.shape.length, s.shape.width) / 2) * ppm);
  for (std::size_t i = 0; i < n; ++i) {
    const RobotGlyph& r = s.robots[i];
    if (r.stuck) d.ring(X(r.x), Y(r.y), reach + 4 * u, 2.5f * u, bad);
    if (r.broadcast) d.ring(X(r.x), Y(r.y), reach + 8 * u, 2.0f * u, with_alpha(agent_colour(def, static_cast<std::int32_t>(i), static_cast<std::int32_t>(s.robots.size())), 0.85f));
    if (n <= 64) d.text(X(r.x) + reach + 2 * u, Y(r.y) - reach, std::to_string(i), 12.0f * u, r.stuck ? bad : ink);
  }
}

// the heads-up line: step, time, gain, δ against τ, first-hit and settled-so-far
void draw_hud(const FrameSnapshot& s, std::int32_t width, float u, DrawList& d) {
  std::string hud = "step " + std::to_string(s.step) + " / " + std::to_string(s.steps) + "    t = " +
                    fmt("%.2f s", s.time) + "    a(k) = " + fmt("%.4f", s.gain) + "    δ = " +
                    fmt("%.3e", s.disagreement) + (s.below ? " ≤ " : " > ") + "τ = " + fmt("%.3e", s.threshold);
  d.rect(static_cast<float>(width) / 2, 18 * u, static_cast<float>(width) / 2, 18 * u, 0, {0.95f, 0.95f, 0.96f, 1});
  const float w = d.text(14 * u, 25 * u, hud, 17.0f * u, ink);
  const std::string flags = s.first_hit ? "    first-hit at " + std::to_string(*s.first_hit) : "    no first-hit yet";
  const float w2 = d.text(14 * u + w, 25 * u, flags, 17.0f * u, s.first_hit ? good : bad);
  float w3 = 0.0f;
  if (!s.trend.empty())  // an envelope that grows outranks "settled so far"
    w3 = d.text(14 * u + w + w2, 25 * u, "    UNSTABLE: " + s.trend, 17.0f * u, bad);
  else if (s.below_since)
    w3 = d.text(14 * u + w + w2, 25 * u, "    settled since " + std::to_string(*s.below_since) + " (so far)", 17.0f * u,
                settle_ink);
  const float wd = d.text(static_cast<float>(width) - 14 * u, 25 * u, "d = " + s.delay, 17.0f * u, ink, 1.0f);
  if (!s.robots_status.empty()) {  // right-aligned before "d = ", never over the left part
    const Rgba tone = s.robots_tone == 0 ? good : s.robots_tone == 1 ? amber : bad;
    const float right = static_cast<float>(width) - 14 * u - wd - 24 * u;
    const float room = right - (14 * u + w + w2 + w3 + 16 * u);
    if (d.text_width(s.robots_status, 17.0f * u) <= room) d.text(right, 25 * u, s.robots_status, 17.0f * u, tone, 1.0f);
    else d.text(14 * u, 54 * u, s.robots_status, 15.0f * u, tone);  // no room: under the bar, over the arena's corner
  }
}

// the side panel's inset: the states so far against the step, with the threshold band
void draw_inset(const FrameSnapshot& s, const RenderDef& def, const FrameLayout& L, std::int32_t width, DrawList& d) {
  const float u = L.u;
  Axes p;
  p.left = L.panel_left + 62 * u;
  p.right = static_cast<float>(width) - 16 * u;
  p.top = L.inset_top;
  p.bottom = L.inset_bottom;
  p.x_lo = 0, p.x_hi = static_cast<double>(std::max<std::int64_t>(1, s.steps));
  const double pad = 0.05 * (s.plot_hi - s.plot_lo);
  p.y_lo = s.plot_lo - pad, p.y_hi = s.plot_hi + pad;
  draw_axes(d, p, s.plot_x_of_2d ? "agent states, x coordinate" : "agent states", "step", "", u);
  const std::size_t pts = s.plot_steps.size();
  plot_states(d, p, {.steps = s.plot_steps.data(), .states = s.plot_states.data(), .points = pts, .agents = s.plot_agents,
                     .band_centre = s.consensus_estimate, .band_width = s.threshold, .band_alpha = 0.25f, .line_width = 1.6f},
              def, u);
  if (pts > 0) d.line(p.px(static_cast<double>(s.step)), p.top, p.px(static_cast<double>(s.step)), p.bottom, 1.0f * u, faint);
}

// the caption, one line per " · " part, and the legend
void draw_caption(const FrameSnapshot& s, const FrameLayout& L, DrawList& d) {
  const float u = L.u;
  // caption, one line per " · " part
  float y = L.caption_top;
  const float cx = L.panel_left + 16 * u;
  for (std::size_t start = 0; start <= s.caption.size();) {
    const std::size_t dot = s.caption.find(" · ", start);
    const std::size_t end = dot == std::string::npos ? s.caption.size() : dot;
    d.text(cx, y, s.caption.substr(start, end - start), 14.0f * u, ink);
    y += 20 * u;
    if (dot == std::string::npos) break;
    start = dot + std::string_view(" · ").size();
  }
  y += 6 * u;
  // the legend, one entry a line when the panel is too narrow for two (small frames)
  const float room = L.width - cx - 8 * u;
  const float size = 13.0f * u, step = std::max(20 * u, DrawList::min_text_size + 3);
  const char* ring = "ring: target", *disc = "faint disc: the value the others hold (k - d)";
  if (d.text_width(std::string(ring) + "   " + disc, size) <= room) {
    d.text(cx, y, std::string(ring) + "   " + disc, size, faint);
  } else {
    d.text(cx, y, ring, size, faint);
    y += step;
    d.text(cx, y, disc, size, faint);
  }
  y += step;
  d.text(cx, y, s.event_triggered ? "outer ring: broadcast at this step" : "dots: values in flight along the links", size,
         faint);
  if (s.lossy && !s.event_triggered) {
    y += step;
    d.text(cx, y, "crosses: values lost on their link", size, faint);
  }
}

}  // namespace

void compose_frame(const FrameSnapshot& s, const RenderDef& def, std::int32_t width, std::int32_t height, DrawList& d) {
  d.clear();
  const FrameLayout layout(width, height);
  const Axes a = frame_arena(s, width, height);
  draw_arena(s, a, layout.u, d);
  draw_obstacles(s, a, layout.u, d);
  draw_links(s, def, a, layout.u, d);
  draw_robots(s, def, a, layout.u, d);
  draw_hud(s, width, layout.u, d);
  draw_inset(s, def, layout, width, d);
  draw_caption(s, layout, d);
}

}  // namespace vipro::render
