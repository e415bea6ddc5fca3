#include <catch2/catch.hpp>
#include <algorithm>
#include <fstream>
#include <iterator>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "../golden_images.hpp"
#include "vipro/render/compose.hpp"
#include "vipro/render/encode.hpp"
#include "vipro/sim/frames.hpp"

using namespace vipro;
namespace fs = std::filesystem;

namespace {

using testing::golden_dir;
using testing::differing;

render::Image draw(render::GlCanvas& canvas, const render::DrawList& list, int w, int h) {
  canvas.draw(list, w, h, {1, 1, 1});
  render::Image img{w, h, {}};
  canvas.read_rgb(img.rgb);
  return img;
}

double psnr(const render::Image& a, const render::Image& b) {
  REQUIRE(a.width == b.width);
  REQUIRE(a.height == b.height);
  double se = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = static_cast<double>(a.rgb[i]) - b.rgb[i];
    se += d * d;
  }
  const double mse = se / static_cast<double>(a.rgb.size());
  return mse == 0.0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

// a fixed scene: three robots in a row, their links, values in flight, ghosts and trails
render::FrameSnapshot fixed_snapshot() {
  render::FrameSnapshot s;
  s.step = 120, s.steps = 400, s.time = 6.0, s.gain = 0.05, s.disagreement = 0.5, s.threshold = 0.001, s.delay = "10";
  s.caption = "ring of 3 agents · delay 10";
  s.min_x = -1.5, s.max_x = 1.5, s.min_y = -1.0, s.max_y = 1.0;
  s.robots = {{-0.8, -0.5, 0.3, -0.6, -0.5, -0.9, -0.5, false, {}}, {0.0, 0.0, 1.2, 0.1, 0.0, 0.2, 0.1, false, {}}, {0.8, 0.5, -2.0, 0.7, 0.5, 0.5, 0.5, false, {}}};
  s.edges = {{0, 1}, {1, 2}, {0, 2}};
  s.messages = {{0, 1, 0.3}, {1, 0, 0.6}, {2, 1, 0.5}, {0, 2, 0.8}};
  s.trail_length = 3;
  s.trail = {-1.0, -0.6, -0.9, -0.55, -0.8, -0.5, 0.0, -0.3, 0.0, -0.15, 0.0, 0.0, 1.0, 0.5, 0.9, 0.5, 0.8, 0.5};
  s.plot_agents = 3;
  s.plot_steps = {0, 40, 80, 120};
  s.plot_states = {-1.0f, -0.5f, -0.3f, -0.2f, 0.5f, 0.3f, 0.1f, 0.05f, 1.0f, 0.6f, 0.4f, 0.3f};
  s.plot_lo = -1.0, s.plot_hi = 1.0;
  return s;
}


}  // namespace

TEST_CASE("a frame of a fixed scene matches the golden image, and the comparison catches changes", "[render]") {
  render::Font font("");
  render::GlCanvas canvas(render::Antialiasing::shader, 4, font);
  render::DrawList list(&font);
  const render::RenderDef def;
  constexpr int w = 640, h = 360;
  render::compose_frame(fixed_snapshot(), def, w, h, list);
  const render::Image img = draw(canvas, list, w, h);
  const fs::path golden = golden_dir / "frame_fixed.png";
  if (std::getenv("VIPRO_UPDATE_GOLDEN")) render::write_png(golden, img);
  const render::Image want = render::read_png(golden);
  // llvmpipe is deterministic; the bound leaves room for another Mesa version's rounding
  // (and a per-pixel tolerance: at most 20 pixels may differ by more than 32 levels)
  CHECK(psnr(img, want) > 40.0);
  CHECK(differing(img, want) <= 20);

  render::FrameSnapshot moved = fixed_snapshot();
  moved.robots[1].x += 0.06;  // about 5 px
  render::compose_frame(moved, def, w, h, list);
  CHECK(differing(draw(canvas, list, w, h), want) > 100);

  render::FrameSnapshot unlinked = fixed_snapshot();
  unlinked.edges.pop_back();  // the long 0-2 link and the value travelling on it
  unlinked.messages.pop_back();
  render::compose_frame(unlinked, def, w, h, list);
  CHECK(differing(draw(canvas, list, w, h), want) > 60);
}

TEST_CASE("shader anti-aliasing gives soft edges, MSAA too, none gives hard ones", "[render]") {
  render::Font font("");
  for (render::Antialiasing aa : {render::Antialiasing::shader, render::Antialiasing::msaa, render::Antialiasing::none}) {
    render::GlCanvas canvas(aa, 4, font);
    render::DrawList list(&font);
    list.line(10, 10, 90, 40, 3.0f, {0, 0, 0, 1});
    const render::Image img = draw(canvas, list, 100, 50);
    int partial = 0;
    for (std::size_t i = 0; i < img.rgb.size(); i += 3)
      if (img.rgb[i] > 20 && img.rgb[i] < 235) ++partial;
    INFO("antialiasing mode " << static_cast<int>(aa) << ", samples " << canvas.samples());
    if (aa == render::Antialiasing::none)
      CHECK(partial < 5);
    else
      CHECK(partial > 60);  // grey pixels along both sides of an 85 px slanted line
  }
}

TEST_CASE("frames and video of a short run: count, size, content, and change", "[render]") {
  const scene::Model m = scene::load_default({"steps=40", "render.every=4", "render.width=160", "render.height=96",
                                             "render.video_preset=ultrafast"});
  const fs::path dir = fs::temp_directory_path() / "vipro_test_frames";
  fs::remove_all(dir);
  fs::create_directories(dir);
  render::Font font("");
  render::GlCanvas canvas(m.render.antialiasing, m.render.samples, font);
  render::DrawList list(&font);
  const bool ffmpeg = render::find_ffmpeg().has_value();
  render::EncodeResult result;
  {
    render::Encoder enc(dir, m.render, true, ffmpeg);
    sim::FrameSource frames(m, "test", [&](const render::FrameSnapshot& s) {
      render::compose_frame(s, m.render, m.render.width, m.render.height, list);
      auto img = std::make_shared<render::Image>(draw(canvas, list, m.render.width, m.render.height));
      enc.push(img);
    });
    sim::StepObserver* obs[] = {&frames};
    sim::run(m, obs);
    result = enc.finish();
    CHECK(frames.frames() == 11);  // steps 0, 4, ..., 40
  }
  CHECK(result.error.empty());
  CHECK(result.frames == 11);
  std::vector<render::Image> imgs;
  for (int k = 0; k < 11; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", k);
    REQUIRE(fs::exists(dir / "frames" / name));
    imgs.push_back(render::read_png(dir / "frames" / name));
    CHECK(imgs.back().width == 160);
    CHECK(imgs.back().height == 96);
    int dark = 0;  // not blank: robots, text and axes put dark pixels on the white background
    for (std::size_t i = 0; i < imgs.back().rgb.size(); i += 3) dark += imgs.back().rgb[i] < 128;
    CHECK(dark > 50);
  }
  CHECK_FALSE(fs::exists(dir / "frames" / "frame_000011.png"));
  CHECK(psnr(imgs.front(), imgs.back()) < 40.0);  // the robots moved, the plot grew
  if (!ffmpeg) {
    WARN("ffmpeg is not installed: video not checked");
  } else {
    REQUIRE(fs::exists(dir / "video.mp4"));
    const std::string cmd = "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                            "stream=nb_read_frames,width,height -of csv=p=0 '" + (dir / "video.mp4").string() + "'";
    std::FILE* p = popen(cmd.c_str(), "r");
    REQUIRE(p);
    char buf[128] = {0};
    const std::size_t got = std::fread(buf, 1, sizeof buf - 1, p);
    pclose(p);
    CHECK(std::string(buf, got).find("160,96,11") == 0);
  }
  fs::remove_all(dir);
}

TEST_CASE("text: the built-in strokes stand in for a missing default font, and a font the user names must load", "[render]") {
  CHECK_THROWS_AS(render::Font("/no/such/font.ttf"), render::FontError);
  CHECK_THROWS_AS(render::Font("/dev/zero"), render::FontError);
  CHECK_THROWS_AS(render::Font(VIPRO_SOURCE_DIR "/README.md"), render::FontError);
  render::Font missing = render::Font::strokes();
  CHECK_FALSE(missing.has_truetype());
  render::Font dejavu("");
  render::DrawList a(&missing), b(&dejavu);
  CHECK(a.text(0, 20, "step 800 δ ≤ τ", 14.0f, {0, 0, 0, 1}) > 50.0f);
  CHECK(a.vertices().size() > 60);
  if (dejavu.has_truetype()) CHECK(b.text(0, 20, "step 800 δ ≤ τ", 14.0f, {0, 0, 0, 1}) > 50.0f);
}

// The font loader on broken fonts: DejaVu Sans cut short and with bytes flipped, deterministically.
// Each must load or throw FontError (under ASan in CI: and touch no memory it should not).
TEST_CASE("broken fonts load or are refused with a FontError, never worse", "[render]") {
  std::ifstream in("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", std::ios::binary);
  if (!in) {
    WARN("DejaVu Sans is not installed: no font to break");
    return;
  }
  const std::vector<std::uint8_t> good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_NOTHROW(render::Font::from_bytes(good));
  std::uint64_t state = 12345;
  auto next = [&] {  // SplitMix64: a fixed sequence of cuts and flips
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  int refused = 0;
  for (int t = 0; t < 60; ++t) {
    std::vector<std::uint8_t> bad = good;
    if (t % 3 == 0) bad.resize(next() % bad.size());
    const int flips = 1 + static_cast<int>(next() % 64);
    for (int f = 0; f < flips && !bad.empty(); ++f) bad[next() % std::min<std::size_t>(bad.size(), 4096)] ^= static_cast<std::uint8_t>(next());
    try {
      (void)render::Font::from_bytes(bad);
    } catch (const render::FontError&) {
      ++refused;
    }
  }
  CHECK(refused > 0);
  CHECK_THROWS_AS(render::Font::from_bytes({}), render::FontError);
}
