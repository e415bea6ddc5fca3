#include "vipro/render/encode.hpp"

#include <png.h>
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "ffmpeg_pipe.hpp"
#include "vipro/core/stop.hpp"
#include "vipro/io/files.hpp"

namespace vipro::render {

namespace fs = std::filesystem;

namespace {

// libpng's errors, kept for our message instead of printed as a bare "libpng error: Write Error"
struct PngErrors {
  char message[200] = "PNG encoding failed";
  int system_error = 0;  // errno when it happened (a full disk, a file size limit)
};

[[noreturn]] void on_png_error(png_structp png, png_const_charp message) {
  auto* e = static_cast<PngErrors*>(png_get_error_ptr(png));
  e->system_error = errno;
  std::snprintf(e->message, sizeof e->message, "%s", message);
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

}  // namespace

void write_png(const fs::path& file, const Image& img) {
  io::AtomicFile out(file);
  PngErrors errors;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &errors, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::string why = errors.message;
    if (errors.system_error != 0) why += std::string(" (") + std::strerror(errors.system_error) + ")";
    throw io::OutputError(file.string() + ": cannot write the PNG: " + why);  // out removes its temporary file
  }
  png_init_io(png, out.stream());
  png_set_compression_level(png, 1);
  png_set_filter(png, 0, PNG_FILTER_SUB);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t row = static_cast<std::size_t>(img.width) * 3;
  for (std::int32_t y = 0; y < img.height; ++y)
    png_write_row(png, img.rgb.data() + static_cast<std::size_t>(y) * row);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  out.commit();
}

Image read_png(const fs::path& file) {
  png_image im;
  std::memset(&im, 0, sizeof im);
  im.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&im, file.c_str()))
    throw std::runtime_error(file.string() + ": cannot read PNG: " + im.message);
  im.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<std::int32_t>(im.width);
  out.height = static_cast<std::int32_t>(im.height);
  out.rgb.resize(PNG_IMAGE_SIZE(im));
  if (!png_image_finish_read(&im, nullptr, out.rgb.data(), 0, nullptr))
    throw std::runtime_error(file.string() + ": cannot read PNG: " + im.message);
  return out;
}

std::optional<fs::path> find_ffmpeg() {
  const char* path = std::getenv("PATH");
  if (!path) return std::nullopt;
  std::string p(path);
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = std::min(p.find(':', start), p.size());
    const fs::path candidate = fs::path(p.substr(start, end - start)) / "ffmpeg";
    if (end > start && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

// A consumer thread with a bounded queue.
struct Encoder::Sink {
  std::mutex m;
  std::condition_variable cv;
  std::deque<std::shared_ptr<const Image>> queue;
  static constexpr std::size_t capacity = 4;
  bool closing = false;
  std::string error;
  bool stopped = false;  // asked to stop (vipro/core/stop.hpp): error is "interrupted"
  bool finished = false;  // the thread is done with every frame and the close
  // raised by the thread that pushes frames when its stop check says so while it waits for this
  // one: the check may answer in that thread only (a call from Python, src/python/call_stop.hpp)
  std::atomic<bool> cancelled{false};
  std::int64_t count = 0;
  std::function<void(const Image&, std::int64_t)> consume;
  std::function<void()> close;  // after the last frame (and on error)
  std::thread thread;

  void start() {
    thread = std::thread([this] {
      // A dead ffmpeg must show up as EPIPE on this thread's writes, not as a SIGPIPE that kills
      // the process: blocked here, on this thread only, so the library sets no process-wide handler.
      sigset_t pipe_only;
      sigemptyset(&pipe_only);
      sigaddset(&pipe_only, SIGPIPE);
      pthread_sigmask(SIG_BLOCK, &pipe_only, nullptr);
      for (;;) {
        std::shared_ptr<const Image> img;
        {
          std::unique_lock lock(m);
          cv.wait(lock, [&] { return !queue.empty() || closing; });
          if (queue.empty()) break;
          img = std::move(queue.front());
          queue.pop_front();
        }
        cv.notify_all();
        if (error.empty() && cancelled) {
          std::lock_guard lock(m);
          error = Stopped().what(), stopped = true;  // the frames left are not written
        }
        if (error.empty()) {
          try {
            consume(*img, count++);
          } catch (const Stopped& e) {
            std::lock_guard lock(m);
            error = e.what(), stopped = true;
          } catch (const std::exception& e) {
            std::lock_guard lock(m);
            error = e.what();
          }
        }
      }
      try {
        if (close) close();
      } catch (const Stopped& e) {
        if (error.empty()) error = e.what();
        stopped = true;
      } catch (const std::exception& e) {
        if (error.empty()) error = e.what();
      }
      {
        std::lock_guard lock(m);
        finished = true;
      }
      cv.notify_all();
    });
  }
  // waits until ready() in slices, asking the stop check of this (the pushing) thread in between
  template <class Ready>
  bool wait_or_cancel(std::unique_lock<std::mutex>& lock, Ready ready) {
    while (!cv.wait_for(lock, FfmpegPipe::wait_slice, ready))
      if (stop::requested()) {
        cancelled = true;
        cv.notify_all();
        return false;
      }
    return true;
  }
  void push(std::shared_ptr<const Image> img) {
    std::unique_lock lock(m);
    // once cancelled, frames are dropped: the run's own stop check ends it at a step boundary
    if (cancelled || !wait_or_cancel(lock, [&] { return queue.size() < capacity; })) return;
    queue.push_back(std::move(img));
    cv.notify_all();
  }
  void join() {
    if (!thread.joinable()) return;
    {
      std::unique_lock lock(m);
      closing = true;
      cv.notify_all();
      if (!wait_or_cancel(lock, [&] { return finished; })) cv.wait(lock, [&] { return finished; });
    }
    thread.join();
  }
};

Encoder::Encoder(const fs::path& dir, const RenderDef& def, bool frames, bool video) {
  if (frames) {
    auto sink = std::make_unique<Sink>();
    const fs::path folder = dir / "frames";
    fs::create_directories(folder);
    sink->consume = [folder](const Image& img, std::int64_t n) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(n));
      write_png(folder / name, img);
    };
    sinks_.push_back(std::move(sink));
  }
  if (video) {
    if (const auto ffmpeg = find_ffmpeg()) {
      auto pipe = std::make_shared<FfmpegPipe>(dir, def, *ffmpeg);
      auto sink = std::make_unique<Sink>();
      pipe->stop_when(sink->cancelled);
      sink->consume = [pipe](const Image& img, std::int64_t) { pipe->write(img); };
      sink->close = [pipe] { pipe->close(); };
      sinks_.push_back(std::move(sink));
      result_.video = true;
    } else {
      result_.error = "video: ffmpeg is not on PATH (Debian: apt-get install ffmpeg): no video.mp4, PNG frames only";
    }
  }
  for (auto& s : sinks_) s->start();
}

Encoder::~Encoder() { finish(); }

void Encoder::push(std::shared_ptr<const Image> frame) {
  for (auto& s : sinks_) s->push(frame);
  ++result_.frames;
}

EncodeResult Encoder::finish() {
  if (finished_) return result_;
  finished_ = true;
  const std::string earlier = result_.error;  // found before any frame (no ffmpeg)
  for (auto& s : sinks_) {
    s->join();
    if (s->stopped) result_.interrupted = true;
    if (!s->error.empty()) result_.failed = true;
    if (result_.error.empty() && !s->error.empty()) result_.error = s->error;
  }
  if (result_.error.empty()) result_.error = earlier;
  if (!result_.error.empty() && result_.error.rfind("video:", 0) == 0) result_.video = false;
  result_.notice = notice_;
  return result_;
}

}  // namespace vipro::render
