#pragma once
// What `vipro run` renders: frames (PNG and MP4, encoded beside the run) and, at the end, the
// figures (cairo, src/figure). Owns the GL canvas; the simulation reaches it only through
// FrameSource's snapshots and SeriesRecorder's series.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "vipro/figure/run_figures.hpp"
#include "vipro/render/compose.hpp"
#include "vipro/render/encode.hpp"
#include "vipro/sim/frames.hpp"
#include "vipro/sim/series_recorder.hpp"

namespace vipro::app {

class RenderOutput {
 public:
  RenderOutput(const scene::Model& model, std::string caption);  // creates the GL context
  void attach(const std::filesystem::path& dir, std::vector<sim::StepObserver*>& observers);
  // finishes encoding and writes the figures (what happened in `note`)
  enum class Status {
    complete,
    without_video,  // no ffmpeg: frames and figures only (known before the first frame)
    incomplete,     // a frame, the video or a figure failed part-way
  };
  Status finish(const std::filesystem::path& dir, std::string& note);
  std::string written() const;  // ", frames/ (501 PNG), video.mp4, figures states, gain (png, svg)"

 private:
  void render_frame(const render::FrameSnapshot& s);

  const scene::Model& model_;
  std::string caption_;
  render::Font font_;
  render::GlCanvas canvas_;
  render::DrawList list_;
  std::unique_ptr<render::Encoder> encoder_;
  std::unique_ptr<sim::FrameSource> frames_;
  std::unique_ptr<sim::SeriesRecorder> series_;
  render::EncodeResult result_;
  std::vector<std::string> figures_written_;  // "states", "disagreement", ... (in each of the scene's formats)
};

// the scene's look and size for its figures: palette, font, figure_size, figure_dpi
figure::Style figure_style(const render::RenderDef& def);
figure::Page figure_page(const render::RenderDef& def);
// --format NAME...: png, svg or pdf (InputError at --format otherwise), each once; none: `fallback`
std::vector<figure::Format> figure_formats(const std::vector<std::string>& names, std::vector<figure::Format> fallback);
// "DIR/stem.png, DIR/stem.svg": the files a figure written in these formats is
std::string figure_files(const std::filesystem::path& stem, const std::vector<figure::Format>& formats);
// a run's figures into dir, in the scene's formats (render.figure_formats); returns their names
// ("states", "paths", ...)
std::vector<std::string> write_figures(const figure::Series& series, const render::RenderDef& def,
                                       const std::filesystem::path& dir);

}  // namespace vipro::app
