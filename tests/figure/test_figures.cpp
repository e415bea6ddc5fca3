// The figures: curves where the data says, labels that overlap nothing, the same bytes every time,
// fonts embedded, and one golden image per kind of figure.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../golden_images.hpp"
#include "vipro/figure/draw.hpp"
#include "vipro/figure/run_figures.hpp"
#include "vipro/figure/stability_map.hpp"
#include "vipro/figure/sweep_figure.hpp"
#include "vipro/render/encode.hpp"

using namespace vipro;
namespace fs = std::filesystem;

namespace {

using testing::golden_dir;
using testing::differing;

// a run of `agents` agents over 1000 steps: agent i starts at i and decays to 1; in 2-D its y
// starts at -i; with robots, they drive from (i, 0) to (3, i / 2) round a disc
figure::Series synthetic(std::int32_t agents, bool two_d, bool robots) {
  figure::Series s;
  s.agents = s.total_agents = agents;
  s.total_steps = 1000;
  s.title = "synthetic";
  s.threshold = 1e-3;
  s.consensus_value = 1.0;
  s.consensus_value_y = -0.5;
  s.first_hit = 580, s.settled = 580;  // one step: the two labels must not overlap
  for (std::int64_t k = 0; k <= 1000; k += 5) {
    s.steps.push_back(k);
    s.gain.push_back(0.02 + 0.0001 * static_cast<double>(k));
    s.disagreement.push_back(std::pow(10.0, -static_cast<double>(k) / 250.0));
  }
  const std::size_t n = s.steps.size();
  for (std::int32_t i = 0; i < agents; ++i)
    for (std::size_t p = 0; p < n; ++p) {
      const double decay = std::exp(-static_cast<double>(s.steps[p]) / 150.0);
      s.states.push_back(static_cast<float>(1.0 + (i - 1.0) * decay));
      if (two_d) s.states_y.push_back(static_cast<float>(-0.5 + (0.5 - i) * decay));
    }
  s.has_connectivity = true;
  for (std::int64_t k = 0; k <= 1000; k += 50) s.lambda2_steps.push_back(k), s.lambda2.push_back(k < 300 ? 0.0 : 0.4);
  for (std::int64_t k = 0; k < 300; k += 7) s.split_steps.push_back(k);
  if (robots) {
    s.robots = agents;
    s.period = 0.05;
    for (std::int32_t i = 0; i < agents; ++i)
      for (std::size_t p = 0; p < n; ++p) {
        const double t = 1.0 - std::exp(-static_cast<double>(s.steps[p]) / 150.0);
        s.robot_x.push_back(static_cast<float>(i + (3.0 - i) * t));
        s.robot_y.push_back(static_cast<float>(0.5 * i * t + 0.8 * std::sin(3.14159 * t)));
        s.tracking.push_back(static_cast<float>(2.0 * (1.0 - t)));
      }
    for (std::size_t p = 0; p < n; ++p) s.physical_disagreement.push_back(2.0 * s.disagreement[p] + 1e-4);
    s.physical_threshold = 0.01;
    s.physical_first_hit = 640;
    for (std::int32_t i = 0; i < agents; ++i) s.slot_x.push_back(3.0), s.slot_y.push_back(0.5 * i);
    render::ObstacleGlyph disc;
    disc.kind = render::ObstacleGlyph::Kind::disc, disc.cx = 1.5, disc.cy = 1.6, disc.radius = 0.3;
    s.obstacles.push_back(disc);
    s.min_x = -0.5, s.min_y = -0.5, s.max_x = 4.0, s.max_y = 3.0;
  }
  return s;
}

render::Image decode(const std::string& png) {
  const fs::path tmp = fs::temp_directory_path() / "vipro_test_figure.png";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << png;
  }
  render::Image img = render::read_png(tmp);
  fs::remove(tmp);
  return img;
}

std::array<int, 3> colour_at(const render::Image& img, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) * 3;
  return {img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
}

bool near(std::array<int, 3> c, figure::Colour want) {
  return std::abs(c[0] - static_cast<int>(want.r * 255)) < 40 && std::abs(c[1] - static_cast<int>(want.g * 255)) < 40 &&
         std::abs(c[2] - static_cast<int>(want.b * 255)) < 40;
}

// the page's pixel row of value y in box b (a PNG at `scale` pixels per point)
double pixel_y(const figure::Layout::Box& b, double y, double scale) {
  const double t = b.log_y ? (std::log10(y) - std::log10(b.y_lo)) / (std::log10(b.y_hi) - std::log10(b.y_lo))
                           : (y - b.y_lo) / (b.y_hi - b.y_lo);
  return (b.bottom - t * (b.bottom - b.top)) * scale;
}
double pixel_x(const figure::Layout::Box& b, double x, double scale) {
  return (b.left + (x - b.x_lo) / (b.x_hi - b.x_lo) * (b.right - b.left)) * scale;
}

// the nearest row within ±4 px of y whose pixel in column x has the colour
int row_of(const render::Image& img, int x, double y, figure::Colour want) {
  for (int dy = 0; dy <= 4; ++dy)
    for (int sgn : {1, -1}) {
      const int yy = static_cast<int>(std::lround(y)) + sgn * dy;
      if (yy >= 0 && yy < img.height && near(colour_at(img, x, yy), want)) return yy;
    }
  return -1000;
}

void no_overlaps(const figure::Layout& l, const figure::Page& page) {
  for (std::size_t i = 0; i < l.texts.size(); ++i) {
    const figure::TextBox& a = l.texts[i];
    INFO("text '" << a.text << "'");
    CHECK(a.x0 >= -0.5);
    CHECK(a.y0 >= -0.5);
    CHECK(a.x1 <= page.width_in * 72.0 + 0.5);
    CHECK(a.y1 <= page.height_in * 72.0 + 0.5);
    for (std::size_t j = i + 1; j < l.texts.size(); ++j) {
      const figure::TextBox& b = l.texts[j];
      INFO("and '" << b.text << "'");
      CHECK_FALSE((a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1));
    }
  }
}


}  // namespace

TEST_CASE("figures: nice ticks step by 1, 2 or 5 times a power of ten, decades are written 10ⁿ", "[figure]") {
  CHECK(figure::nice_ticks(0, 2000, 7) == std::vector<double>{0, 500, 1000, 1500, 2000});
  CHECK(figure::nice_ticks(-1.6, 3.3, 6) == std::vector<double>{-1, 0, 1, 2, 3});
  CHECK(figure::nice_ticks(0.02, 0.12, 5).size() == 6);
  CHECK(figure::tick_label(0.25, 0.05) == "0.25");
  CHECK(figure::tick_label(1500, 500) == "1500");
}

TEST_CASE("figures: the plotted curves lie where the data says", "[figure]") {
  figure::Series s = synthetic(3, false, false);
  const figure::Style style;
  figure::Page page;
  page.dpi = 144.0;  // 2 px a point
  const double scale = 2.0;
  const double k = 150.0, decay = std::exp(-k / 150.0);  // agents 0.63, 1 and 1.37 apart
  const std::size_t p = 30;  // steps[30] = 150
  REQUIRE(s.steps[p] == 150);
  int x_col = [&] {
    figure::Layout l;
    figure::draw(figure::run_figure(figure::Kind::states, s, style), figure::Format::png, page, &l);
    return static_cast<int>(std::lround(pixel_x(l.boxes.at(0), k, scale)));
  }();

  figure::Layout l;
  render::Image img = decode(figure::draw(figure::run_figure(figure::Kind::states, s, style), figure::Format::png, page, &l));
  REQUIRE(img.width == 864);  // 6 x 3.5 in at 144 dpi
  REQUIRE(img.height == 504);
  const figure::Layout::Box b = l.boxes.at(0);
  for (std::int32_t i = 0; i < 3; ++i) {
    const double want = 1.0 + (i - 1.0) * decay;
    INFO("agent " << i);
    if (i != 1) CHECK(std::abs(row_of(img, x_col, pixel_y(b, s.states[static_cast<std::size_t>(i) * s.steps.size() + p], scale), style.agent(i)) -
                               pixel_y(b, want, scale)) <= 2.0);
  }
  // agent 2's colour is absent far from its line
  CHECK_FALSE(near(colour_at(img, x_col, static_cast<int>(pixel_y(b, 0.4, scale))), style.agent(2)));

  img = decode(figure::draw(figure::run_figure(figure::Kind::disagreement, s, style), figure::Format::png, page, &l));
  const figure::Layout::Box d = l.boxes.back();
  CHECK(d.log_y);
  x_col = static_cast<int>(std::lround(pixel_x(d, k, scale)));  // each figure's box is its own
  const double delta = std::pow(10.0, -k / 250.0);
  CHECK(std::abs(row_of(img, x_col, pixel_y(d, delta, scale), figure::blue) - pixel_y(d, delta, scale)) <= 3.0);  // steep

  img = decode(figure::draw(figure::run_figure(figure::Kind::gain, s, style), figure::Format::png, page, &l));
  const figure::Layout::Box g = l.boxes.back();
  x_col = static_cast<int>(std::lround(pixel_x(g, k, scale)));
  CHECK(std::abs(row_of(img, x_col, pixel_y(g, 0.035, scale), figure::blue) - pixel_y(g, 0.035, scale)) <= 2.0);

  // 2-D: x above, y below, boxes aligned, one step axis
  s = synthetic(3, true, false);
  figure::Layout two;
  img = decode(figure::draw(figure::run_figure(figure::Kind::states, s, style), figure::Format::png, page, &two));
  REQUIRE(two.boxes.size() == 2);
  x_col = static_cast<int>(std::lround(pixel_x(two.boxes[1], k, scale)));
  CHECK(two.boxes[0].bottom < two.boxes[1].top);
  CHECK(two.boxes[0].left == two.boxes[1].left);
  CHECK(two.boxes[0].right == two.boxes[1].right);
  const double y0 = -0.5 + 0.5 * decay, y2 = -0.5 - 1.5 * decay;  // agents 0 and 2
  CHECK(std::abs(row_of(img, x_col, pixel_y(two.boxes[1], y0, scale), style.agent(0)) - pixel_y(two.boxes[1], y0, scale)) <= 2.0);
  CHECK(std::abs(row_of(img, x_col, pixel_y(two.boxes[1], y2, scale), style.agent(2)) - pixel_y(two.boxes[1], y2, scale)) <= 2.0);
}

TEST_CASE("figures: no label overlaps another or leaves the page, for every kind and for checks of 1, 8 and 24 scenes", "[figure]") {
  const figure::Style style;
  for (bool small : {false, true}) {
    figure::Page page;
    if (small) page.width_in = 3.4, page.height_in = 2.4;  // a column of a two-column paper
    for (std::int32_t agents : {3, 12, 30}) {  // 30: the colour bar beside the legend
      const figure::Series s = synthetic(agents, true, true);
      for (figure::Kind k : figure::kinds_of(s)) {
        INFO(figure::name(k) << ", " << agents << " agents, " << page.width_in << " in");
        figure::Layout l;
        figure::draw(figure::run_figure(k, s, style), figure::Format::png, page, &l);
        CHECK(l.texts.size() > 5);
        no_overlaps(l, page);
      }
    }
  }
  CHECK(figure::kinds_of(synthetic(3, true, true)).size() == 7);
  CHECK(figure::kinds_of(synthetic(3, false, false)).size() == 4);  // states, disagreement, gain, connectivity
  for (std::size_t n : {1u, 8u, 24u}) {
    std::vector<figure::Series> runs;
    for (std::size_t i = 0; i < n; ++i) {
      runs.push_back(synthetic(4, false, false));
      runs.back().title = "a scene with a long name, number " + std::to_string(i);
    }
    figure::Page page;
    const figure::Figure f = figure::check_figure(runs, style, page);
    figure::Layout l;
    figure::draw(f, figure::Format::png, page, &l);
    INFO(n << " scenes");
    REQUIRE(l.boxes.size() == n);
    // the panels stay a readable size: at least 1.5 x 1 in each, text at 7.5 pt
    for (const auto& b : l.boxes) {
      CHECK(b.right - b.left >= 1.5 * 72);
      CHECK(b.bottom - b.top >= 0.9 * 72);
    }
    no_overlaps(l, page);
    // both verdict labels of every panel were placed
    std::size_t hits = 0, settled = 0;
    for (const auto& t : l.texts) hits += t.text == "hit 580", settled += t.text == "settled 580";
    CHECK(hits == n);
    CHECK(settled == n);
  }
}

TEST_CASE("figures: up to 20 agents get colours of their own, more a colour bar, and the time axis ends after the settling", "[figure]") {
  const figure::Style style;
  for (std::int32_t n : {10, 15, 20}) {
    for (std::int32_t i = 0; i < n; ++i)
      for (std::int32_t j = 0; j < i; ++j) {
        const figure::Colour a = style.agent(i, n), b = style.agent(j, n);
        INFO(n << " agents: " << i << " and " << j);
        CHECK(std::fabs(a.r - b.r) + std::fabs(a.g - b.g) + std::fabs(a.b - b.b) > 0.15f);
      }
  }
  figure::Series s = synthetic(30, false, false);  // settled at 580 of 1000: not cut (more than 4/5)
  const figure::Figure many = figure::run_figure(figure::Kind::states, s, style);
  CHECK(many.panels[0].bar.colour);
  CHECK(many.panels[0].x.hi == 1000);
  s.total_steps = 20000;
  const figure::Figure cut = figure::run_figure(figure::Kind::states, s, style);
  CHECK(cut.panels[0].x.hi == 800);  // a round number past 1.25 x 580
  figure::Layout l;
  figure::draw(cut, figure::Format::png, figure::Page{}, &l);
  bool note = false, tau_whole = false;
  for (const auto& t : l.texts) {
    note |= t.text.find("20000") != std::string::npos;  // "the run went on to step 20000", maybe wrapped
    tau_whole |= t.text.find("τ = ") != std::string::npos;
  }
  CHECK(note);
  CHECK(tau_whole);  // "τ" and "= 0.0…" on one line
  CHECK_FALSE(figure::run_figure(figure::Kind::states, synthetic(12, false, false), style).panels[0].bar.colour);
}

TEST_CASE("figures: PNG, SVG and PDF come out the same bytes every time, sized as asked, fonts embedded", "[figure]") {
  const figure::Series s = synthetic(3, true, true);
  const figure::Figure f = figure::run_figure(figure::Kind::paths, s, figure::Style{});
  figure::Page page;
  page.width_in = 3.5, page.height_in = 2.5, page.dpi = 300;
  const std::string svg = figure::draw(f, figure::Format::svg, page);
  figure::draw(figure::run_figure(figure::Kind::states, s, figure::Style{}), figure::Format::svg, page);  // cairo's ids move on
  CHECK(figure::draw(f, figure::Format::svg, page) == svg);
  const std::string pdf = figure::draw(f, figure::Format::pdf, page);
  CHECK(figure::draw(f, figure::Format::pdf, page) == pdf);
  const std::string png = figure::draw(f, figure::Format::png, page);
  CHECK(figure::draw(f, figure::Format::png, page) == png);

  CHECK(svg.find("width=\"252pt\" height=\"180pt\"") != std::string::npos);  // 3.5 x 2.5 in
  CHECK(svg.find("<symbol") != std::string::npos);  // glyphs as outlines: the font travels with the file
  CHECK(pdf.rfind("%PDF-", 0) == 0);
  CHECK(pdf.find("/FontFile2") != std::string::npos);  // the font, embedded (a subset)
  CHECK(pdf.find("/CreationDate") == std::string::npos);
  CHECK(pdf.find("/MediaBox [ 0 0 252 180 ]") != std::string::npos);
  const render::Image img = decode(png);
  CHECK(img.width == 1050);
  CHECK(img.height == 750);

  figure::Page bad = page;
  bad.font_file = VIPRO_SOURCE_DIR "/README.md";
  CHECK_THROWS_AS(figure::draw(f, figure::Format::pdf, bad), std::runtime_error);
  bad.font_file = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (fs::exists(bad.font_file)) CHECK(figure::draw(f, figure::Format::pdf, bad).find("/FontFile2") != std::string::npos);
}

TEST_CASE("figures: a long series is thinned to what a stroke can show, keeping its extremes", "[figure]") {
  figure::Figure f;
  figure::Panel p;
  figure::Line l;
  for (int i = 0; i < 1000000; ++i) {
    l.x.push_back(i);
    l.y.push_back(i == 654321 ? 5.0 : std::sin(i * 0.001));  // one spike among a million points
  }
  p.lines.push_back(std::move(l));
  f.panels.push_back(std::move(p));
  figure::Page page;
  const std::string svg = figure::draw(f, figure::Format::svg, page);
  CHECK(svg.size() < 400000);  // a million points would take some 20 MB
  figure::Layout layout;
  page.dpi = 72;
  const std::string png = figure::draw(f, figure::Format::png, page, &layout);
  const render::Image img = decode(png);
  const auto& b = layout.boxes.at(0);
  const int x = static_cast<int>(std::lround(pixel_x(b, 654321, 1.0)));
  bool spike = false;  // a 1 px line, anti-aliased: some ink near (x, 4.5)
  const int y = static_cast<int>(std::lround(pixel_y(b, 4.5, 1.0)));
  for (int dx = -2; dx <= 2; ++dx)
    for (int dy = -2; dy <= 2; ++dy) spike |= colour_at(img, x + dx, y + dy)[0] < 180;
  CHECK(spike);
}

TEST_CASE("figures: each kind matches its golden image, and the comparison catches changes", "[figure][golden]") {
  // regenerate: VIPRO_UPDATE_GOLDEN=1 build/release/tests/test_figure "[golden]"
  const figure::Series s = synthetic(4, true, true);
  figure::Page page;
  page.dpi = 72.0;  // 432 x 252: small files, every element still visible
  std::vector<std::pair<std::string, figure::Figure>> figures;
  for (figure::Kind k : figure::kinds_of(s)) figures.emplace_back(figure::name(k), figure::run_figure(k, s, figure::Style{}));
  figures.emplace_back("map", figure::stability_map("synthetic", "neighbor model", {0.01, 0.2, 12}, {0, 70, 8}, [] {
    std::vector<double> rho;
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 12; ++i) rho.push_back(0.9 + 0.02 * i + 0.01 * j);
    return rho;
  }()));
  figure::SweepPlot sweep;
  sweep.title = "synthetic sweep";
  sweep.x.label = "network.delay", sweep.y.label = "first_hit";
  for (const char* mode : {"constant", "adaptive"}) {
    figure::SweepGroup g;
    g.label = std::string("gain.mode = ") + mode;
    for (int d = 0; d <= 70; d += 10) {
      const double m = mode[0] == 'c' ? 60.0 + 0.4 * d * d : 300.0 + 12.0 * d;
      g.x.push_back(d), g.median.push_back(m), g.p10.push_back(0.9 * m), g.p90.push_back(1.15 * m);
    }
    sweep.groups.push_back(std::move(g));
  }
  sweep.note = "3 of 48 runs have no first_hit and are left out";
  figures.emplace_back("sweep", figure::sweep_figure(sweep, figure::Style{}));
  std::vector<figure::Series> eight(8, synthetic(4, false, false));
  for (std::size_t i = 0; i < eight.size(); ++i) eight[i].title = "scene " + std::to_string(i);
  figure::Page check_page;
  figures.emplace_back("check", figure::check_figure(eight, figure::Style{}, check_page));
  for (const auto& [name, f] : figures) {
    INFO(name);
    figure::Page at = name == "check" ? check_page : page;
    at.dpi = 72.0;
    const std::string png = figure::draw(f, figure::Format::png, at);
    const fs::path golden = golden_dir / ("figure_" + name + ".png");
    if (std::getenv("VIPRO_UPDATE_GOLDEN")) {
      std::ofstream(golden, std::ios::binary) << png;
    }
    REQUIRE(fs::exists(golden));
    const render::Image img = decode(png), want = render::read_png(golden);
    REQUIRE(img.width == want.width);
    REQUIRE(img.height == want.height);
    // cairo and FreeType are deterministic; the bound leaves room for another version's
    // anti-aliasing: at most 1 % of the pixels may differ by more than 32 levels
    CHECK(differing(img, want) <= img.width * img.height / 100);
  }
  // a changed figure fails: the states of the first agent shifted by a tenth of the range
  figure::Series moved = s;
  for (std::size_t p = 0; p < moved.steps.size(); ++p) moved.states[p] += 0.3f;
  const render::Image img = decode(figure::draw(figure::run_figure(figure::Kind::states, moved, figure::Style{}), figure::Format::png, page));
  CHECK(differing(img, render::read_png(golden_dir / "figure_states.png")) > img.width * img.height / 100);
}
