#pragma once
// ffmpeg fed raw RGB frames through a pipe, writing the video under a fresh temporary name that is
// renamed onto video.mp4 only when ffmpeg exits 0 (its stderr goes to DIR/.ffmpeg.log).
//
// Stopping (vipro/core/stop.hpp) reaches it wherever it waits: ffmpeg runs in its own process group,
// so a Ctrl-C to the terminal's group reaches vipro alone, and vipro then kills ffmpeg (and whatever
// it started) itself; the pipe is non-blocking and every wait for it, or for ffmpeg's exit, is a
// poll of at most wait_slice that asks the stop check in between. So an ffmpeg that stops reading,
// or never exits, cannot make a SIGTERM wait: the write or close throws Stopped. It also stops when
// the thread that feeds it is told to (stop_when): the stop check may answer only in the thread
// that started the run (a Python call, src/python/call_stop.hpp), which then raises that flag.

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <filesystem>

#include "vipro/io/files.hpp"
#include "vipro/render/encode.hpp"

namespace vipro::render {

class FfmpegPipe {
 public:
  FfmpegPipe(const std::filesystem::path& dir, const RenderDef& def, std::filesystem::path ffmpeg);
  ~FfmpegPipe();  // an ffmpeg still running (an error elsewhere) is killed and reaped
  FfmpegPipe(const FfmpegPipe&) = delete;
  FfmpegPipe& operator=(const FfmpegPipe&) = delete;

  void write(const Image& img);  // the first frame starts ffmpeg with its size
  void close();                  // end of input; waits for ffmpeg and renames the video into place
  void stop_when(const std::atomic<bool>& flag) { cancelled_ = &flag; }

  static constexpr std::chrono::milliseconds wait_slice{50};

 private:
  void start(std::int32_t width, std::int32_t height);
  void wait_writable();      // until the pipe takes bytes (or is broken); Stopped when asked to stop
  int wait_for_exit();       // ffmpeg's wait status; Stopped when asked to stop
  [[noreturn]] void stop();  // kills ffmpeg's process group, discards the video, throws Stopped
  void kill_encoder();
  bool stop_asked() const;

  RenderDef def_;
  std::filesystem::path ffmpeg_;
  io::TempPath temp_;
  std::filesystem::path log_;
  int fd_ = -1;
  pid_t pid_ = -1;  // also its process group
  const std::atomic<bool>* cancelled_ = nullptr;
};

}  // namespace vipro::render
