#pragma once
// Definition of the off-screen renderer ([render]); parsed and validated by the scene loader.

#include <cstdint>

namespace vipro::render {

struct RenderDef {
  bool enabled = true;        // `--no-render` is the same as false
  std::int32_t width = 1280;  // pixels; 16..7680
  std::int32_t height = 720;  // pixels; 16..4320
  std::int32_t fps = 30;      // video frames per second; 1..240
  std::int32_t every = 4;     // consensus steps per frame; >= 1
  bool frames = true;         // PNG sequence in DIR/frames/
  bool video = true;          // DIR/video.mp4 when ffmpeg is available
};

}  // namespace vipro::render
