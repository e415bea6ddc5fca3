#pragma once
// Definition of the off-screen renderer ([render]); parsed and validated by the scene loader.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "vipro/figure/draw.hpp"

namespace vipro::render {

enum class Antialiasing {
  shader,  // analytic coverage in the fragment shader (default: as good as 4x MSAA here, and faster)
  msaa,    // a multisampled framebuffer resolved with glBlitFramebuffer
  none,
};

struct Rgb {
  float r = 0.0f, g = 0.0f, b = 0.0f;  // 0..1
};

struct RenderDef {
  bool enabled = true;        // `--no-render` is the same as false
  std::int32_t width = 1280;  // pixels; 16..7680
  std::int32_t height = 720;  // pixels; 16..4320
  std::int32_t fps = 30;      // video frames per second; 1..240
  std::int32_t every = 4;     // consensus steps per frame; >= 1
  bool frames = true;         // PNG sequence in DIR/frames/
  bool video = true;          // DIR/video.mp4 when ffmpeg is available
  bool figures = true;        // states, disagreement, gain, ... at the end of a run (docs/figures.md)
  std::vector<figure::Format> figure_formats{figure::Format::png, figure::Format::svg};
  double figure_width_in = 6.0, figure_height_in = 3.5;  // inches
  double figure_dpi = 200.0;                              // the PNG figures' pixels per inch
  Antialiasing antialiasing = Antialiasing::shader;
  std::int32_t samples = 4;   // msaa samples, clamped to GL_MAX_SAMPLES
  std::int32_t trail = 30;    // frames of trail behind each robot; 0: none
  std::int32_t range_circle = -1;  // with a radio range: the robot drawn with its range around it; -1: none
  std::string video_preset = "veryfast";  // libx264 preset
  std::int32_t video_crf = 20;            // libx264 quality, 0..51 (lower: better)
  Rgb background{1.0f, 1.0f, 1.0f};
  std::vector<Rgb> palette;   // robot colours; empty: the built-in ten (matplotlib's tab10)
  std::string font;           // a TrueType file; "": DejaVu Sans, or a built-in stroke font without it
  // where the scene gave `font` (file, line, column), for an error found when the font is read
  std::string font_file;
  std::int64_t font_line = 0, font_column = 0;
};

// the largest font file vipro reads (the scene checks render.font against it, the renderer too)
inline constexpr std::uintmax_t max_font_bytes = std::uintmax_t{64} << 20;

// robot i's colour of `count`: the figures' (figure/palette.hpp), the scene's palette cycled when it has one
Rgb agent_colour(const RenderDef& def, std::int32_t i, std::int32_t count);  // agent i of `count`

}  // namespace vipro::render
