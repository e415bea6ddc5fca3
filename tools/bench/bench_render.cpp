// Renderer throughput at 1280x720 with anti-aliasing, the default scene (ring of 6, robots).
//
//   build/release/tools/bench/vipro_bench_render --benchmark_repetitions=3 --benchmark_report_aggregates_only
//
// Stages separately (compose on the CPU, draw, read back, PNG encode), then end to end:
// BM_EndToEnd/0 writes PNG frames only, /1 the MP4 only, /2 both; items_per_second = frames/s.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "private_dir.hpp"
#include "vipro/render/compose.hpp"
#include "vipro/render/encode.hpp"
#include "vipro/sim/frames.hpp"

using namespace vipro;
namespace fs = std::filesystem;

namespace {

const scene::Model& model() {
  static const scene::Model m = scene::load_default();
  return m;
}

// the default run's snapshot at step 800
const render::FrameSnapshot& snapshot() {
  static const render::FrameSnapshot snap = [] {
    render::FrameSnapshot kept;
    const scene::Model m = scene::load_default({"steps=800"});
    sim::FrameSource f(m, "ring of 6 agents · delay 50", [&](const render::FrameSnapshot& s) { kept = s; });
    sim::StepObserver* obs[] = {&f};
    sim::run(m, obs);
    kept.steps = 2000;
    return kept;
  }();
  return snap;
}

struct Gl {
  render::Font font{""};
  render::GlCanvas canvas{render::Antialiasing::shader, 4, font};
  render::DrawList list{&font};
};

void BM_Compose(benchmark::State& st) {
  Gl g;
  for (auto _ : st) render::compose_frame(snapshot(), model().render, 1280, 720, g.list);
  st.counters["vertices"] = static_cast<double>(g.list.vertices().size());
}

void BM_Draw(benchmark::State& st) {
  Gl g;
  const auto aa = static_cast<render::Antialiasing>(st.range(0));
  render::GlCanvas canvas(aa, 4, g.font);
  render::compose_frame(snapshot(), model().render, 1280, 720, g.list);
  std::vector<std::uint8_t> px;
  for (auto _ : st) {
    canvas.draw(g.list, 1280, 720, {1, 1, 1});
    canvas.read_rgb(px, false);  // glReadPixels waits for the drawing to finish
  }
  st.SetLabel(aa == render::Antialiasing::shader ? "shader AA, + read back" : "msaa x4, + read back");
}

void BM_ReadBack(benchmark::State& st) {
  Gl g;
  render::compose_frame(snapshot(), model().render, 1280, 720, g.list);
  g.canvas.draw(g.list, 1280, 720, {1, 1, 1});
  std::vector<std::uint8_t> px;
  for (auto _ : st) g.canvas.read_rgb(px, true);
}

void BM_EncodePng(benchmark::State& st) {
  Gl g;
  render::compose_frame(snapshot(), model().render, 1280, 720, g.list);
  g.canvas.draw(g.list, 1280, 720, {1, 1, 1});
  render::Image img{1280, 720, {}};
  g.canvas.read_rgb(img.rgb);
  const bench::PrivateDir dir("vipro_bench_png");  // its own: two benchmark runs at once do not meet
  for (auto _ : st) render::write_png(dir / "frame.png", img);
}

void BM_EndToEnd(benchmark::State& st) {
  const int mode = static_cast<int>(st.range(0));
  const scene::Model& m = model();
  const bench::PrivateDir top("vipro_bench_e2e");
  const fs::path dir = top / "e2e";
  Gl g;
  std::int64_t frames = 0;
  for (auto _ : st) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    render::Encoder enc(dir, m.render, mode != 1, mode != 0);
    sim::FrameSource source(m, "ring of 6 agents · delay 50", [&](const render::FrameSnapshot& s) {
      render::compose_frame(s, m.render, m.render.width, m.render.height, g.list);
      g.canvas.draw(g.list, m.render.width, m.render.height, m.render.background);
      auto img = std::make_shared<render::Image>();
      img->width = m.render.width, img->height = m.render.height;
      g.canvas.read_rgb(img->rgb);
      enc.push(std::move(img));
    });
    sim::StepObserver* obs[] = {&source};
    sim::run(m, obs);
    const auto r = enc.finish();
    if (!r.error.empty()) st.SkipWithError(r.error.c_str());
    frames += source.frames();
  }
  st.SetItemsProcessed(frames);
  st.SetLabel(mode == 0 ? "PNG frames" : mode == 1 ? "MP4 (libx264 veryfast)" : "PNG and MP4");
}

}  // namespace

BENCHMARK(BM_Compose)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Draw)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadBack)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EncodePng)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EndToEnd)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK_MAIN();
