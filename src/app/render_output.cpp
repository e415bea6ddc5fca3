#include "render_output.hpp"

#include <algorithm>

#include "vipro/core/stop.hpp"
#include "vipro/scene/error.hpp"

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

figure::Style figure_style(const render::RenderDef& def) {
  figure::Style style;
  for (const render::Rgb& c : def.palette) style.palette.push_back({c.r, c.g, c.b, 1.0f});
  return style;
}

figure::Page figure_page(const render::RenderDef& def) {
  figure::Page page;
  page.width_in = def.figure_width_in, page.height_in = def.figure_height_in, page.dpi = def.figure_dpi;
  page.font_file = def.font;
  return page;
}

std::vector<figure::Format> figure_formats(const std::vector<std::string>& names, std::vector<figure::Format> fallback) {
  if (names.empty()) return fallback;
  std::vector<figure::Format> out;
  for (const std::string& name : names) {
    const figure::Format all[] = {figure::Format::png, figure::Format::svg, figure::Format::pdf};
    const auto* hit = std::find_if(std::begin(all), std::end(all), [&](figure::Format x) { return name == figure::extension(x); });
    if (hit == std::end(all)) throw InputError("--format", 0, 0, "'" + name + "': expected png, svg or pdf");
    if (std::find(out.begin(), out.end(), *hit) == out.end()) out.push_back(*hit);
  }
  return out;
}

std::string figure_files(const fs::path& stem, const std::vector<figure::Format>& formats) {
  std::string s;
  for (figure::Format f : formats) s += (s.empty() ? "" : ", ") + stem.string() + "." + figure::extension(f);
  return s;
}

std::vector<std::string> write_figures(const figure::Series& series, const render::RenderDef& def, const fs::path& dir) {
  std::vector<std::string> written;
  const figure::Style style = figure_style(def);
  const figure::Page page = figure_page(def);
  std::vector<figure::Output> figures;
  for (figure::Kind k : figure::kinds_of(series)) {
    figures.push_back({figure::run_figure(k, series, style), dir / figure::name(k)});
    written.emplace_back(figure::name(k));
  }
  figure::write(figures, def.figure_formats, page);
  return written;
}

RenderOutput::Status RenderOutput::finish(const fs::path& dir, std::string& note) {
  Status status = Status::complete;
  auto add = [&](const std::string& line) { note += (note.empty() ? "" : "\n") + line; };
  if (encoder_) {
    result_ = encoder_->finish();
    if (result_.interrupted) throw Stopped();  // ffmpeg was killed: the run unwinds, exit 130
    if (!result_.notice.empty()) add("note: " + result_.notice);
    if (!result_.error.empty()) {
      add(result_.error);
      status = result_.failed ? Status::incomplete : Status::without_video;
    }
  }
  if (!font_.has_truetype())
    add("note: DejaVu Sans not found (fonts-dejavu-core): text uses a built-in stroke font");
  if (series_) {
    stop::throw_if_requested();  // and between the figures (figure::write)
    try {
      figures_written_ = write_figures(series_->series(), model_.render, dir);
    } catch (const Stopped&) {
      throw;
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
  if (!figures_written_.empty()) {  // ", figures states, disagreement, gain (png, svg)"
    std::string stems, formats;
    for (const std::string& stem : figures_written_) stems += (stems.empty() ? "" : ", ") + stem;
    for (figure::Format f : model_.render.figure_formats) formats += (formats.empty() ? "" : ", ") + std::string(figure::extension(f));
    s += ", figures " + stems + " (" + formats + ")";
  }
  return s;
}

}  // namespace vipro::app
