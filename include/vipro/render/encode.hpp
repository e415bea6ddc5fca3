#pragma once
// Encoding beside the simulation: each sink (PNG frames, MP4 through ffmpeg) runs in its own
// thread behind a small bounded queue, so drawing and simulating do not wait for it.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vipro/render/render_def.hpp"

namespace vipro::render {

// an RGB image, top row first                                     (height x width x 3)
struct Image {
  std::int32_t width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

// PNG with libpng: compression level 1 and the SUB filter (fast, and still a third of raw size).
// Written to a temporary name and renamed; std::runtime_error names the file on failure.
void write_png(const std::filesystem::path& file, const Image& image);
Image read_png(const std::filesystem::path& file);  // for tests and tools

// the ffmpeg on PATH, if any
std::optional<std::filesystem::path> find_ffmpeg();

struct EncodeResult {
  std::int64_t frames = 0;        // frames encoded by each enabled sink
  bool video = false;             // video.mp4 was written
  std::string error;              // the first error of any sink ("" if none)
  bool failed = false;            // a sink failed part-way (not: no ffmpeg to start with)
  bool interrupted = false;       // a sink was asked to stop (vipro/core/stop.hpp); ffmpeg was killed
  std::string notice;             // e.g. "ffmpeg not found: PNG frames only"
};

class Encoder {
 public:
  // frames: DIR/frames/frame_000000.png ...; video: DIR/video.mp4 (renamed when ffmpeg is done)
  Encoder(const std::filesystem::path& dir, const RenderDef& def, bool frames, bool video);
  ~Encoder();  // finishes and joins (use finish() to see errors)
  Encoder(const Encoder&) = delete;
  Encoder& operator=(const Encoder&) = delete;

  // queues a frame; blocks while every slot of a sink's queue is taken
  void push(std::shared_ptr<const Image> frame);
  EncodeResult finish();

 private:
  struct Sink;
  std::vector<std::unique_ptr<Sink>> sinks_;
  std::string notice_;
  bool finished_ = false;
  EncodeResult result_;
};

}  // namespace vipro::render
