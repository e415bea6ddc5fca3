#include "render_output.hpp"

namespace vipro::app {

namespace fs = std::filesystem;

RenderOutput::RenderOutput(const scene::Model& model, std::string caption)
    : model_(model),
      caption_(std::move(caption)),
      font_(model.render.font),
      canvas_(model.render.antialiasing, model.render.samples, font_),
      list_(&font_) {}

void RenderOutput::attach(const fs::path& dir, std::vector<sim::StepObserver*>& observers) {
  const render::RenderDef& def = model_.render;
  if (def.frames || def.video) {
    encoder_ = std::make_unique<render::Encoder>(dir, def, def.frames, def.video);
    frames_ = std::make_unique<sim::FrameSource>(model_, caption_,
                                                 [this](const render::FrameSnapshot& s) { render_frame(s); });
    observers.push_back(frames_.get());
  }
  if (def.figures) {
    series_ = std::make_unique<sim::SeriesRecorder>(model_, model_.name);
    observers.push_back(series_.get());
  }
}

void RenderOutput::render_frame(const render::FrameSnapshot& s) {
  const render::RenderDef& def = model_.render;
  render::compose_frame(s, def, def.width, def.height, list_);
  canvas_.draw(list_, def.width, def.height, def.background);
  auto img = std::make_shared<render::Image>();
  img->width = def.width;
  img->height = def.height;
  canvas_.read_rgb(img->rgb);
  encoder_->push(std::move(img));
}

void write_figures(render::GlCanvas& canvas, render::DrawList& list, const render::Series& series,
                   const render::RenderDef& def, const fs::path& dir) {
  constexpr std::int32_t w = 1200, h = 700;
  const std::pair<render::Figure, const char*> figures[] = {{render::Figure::states, "states.png"},
                                                            {render::Figure::disagreement, "disagreement.png"},
                                                            {render::Figure::gain, "gain.png"},
                                                            {render::Figure::connectivity, "connectivity.png"}};
  for (const auto& [which, name] : figures) {
    if (which == render::Figure::connectivity && !series.has_connectivity) continue;
    render::compose_figure(which, series, def, w, h, list);
    canvas.draw(list, w, h, {1, 1, 1});
    render::Image img{w, h, {}};
    canvas.read_rgb(img.rgb);
    render::write_png(dir / name, img);
  }
}

RenderOutput::Status RenderOutput::finish(const fs::path& dir, std::string& note) {
  Status status = Status::complete;
  auto add = [&](const std::string& line) { note += (note.empty() ? "" : "\n") + line; };
  if (encoder_) {
    result_ = encoder_->finish();
    if (!result_.notice.empty()) add("note: " + result_.notice);
    if (!result_.error.empty()) {
      add(result_.error);
      status = result_.failed ? Status::incomplete : Status::without_video;
    }
  }
  if (!font_.has_truetype())
    add("note: DejaVu Sans not found (fonts-dejavu-core): text uses a built-in stroke font");
  if (series_) {
    try {
      write_figures(canvas_, list_, series_->series(), model_.render, dir);
      figures_written_ = true;
    } catch (const std::exception& e) {
      add(e.what());
      status = Status::incomplete;
    }
  }
  return status;
}

std::string RenderOutput::written() const {
  std::string s;
  if (model_.render.frames && frames_) s += ", frames/ (" + std::to_string(frames_->frames()) + " PNG)";
  if (result_.video) s += ", video.mp4";
  if (figures_written_) s += ", states.png, disagreement.png, gain.png";
  if (figures_written_ && series_ && series_->series().has_connectivity) s += ", connectivity.png";
  return s;
}

}  // namespace vipro::app
