#include "ffmpeg_pipe.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "vipro/core/stop.hpp"

extern char** environ;

namespace vipro::render {

namespace fs = std::filesystem;

namespace {

// how ffmpeg ended, for the message: "exit 1" or "killed by signal 9"
std::string describe_status(int status) {
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "exit " + std::to_string(WEXITSTATUS(status));
}

}  // namespace

FfmpegPipe::FfmpegPipe(const fs::path& dir, const RenderDef& def, fs::path ffmpeg)
    : def_(def), ffmpeg_(std::move(ffmpeg)), temp_(dir / "video.mp4"), log_(dir / ".ffmpeg.log") {
  ::close(temp_.take_descriptor());  // ffmpeg opens the name itself
}

FfmpegPipe::~FfmpegPipe() { kill_encoder(); }

void FfmpegPipe::write(const Image& img) {
  if (pid_ < 0) start(img.width, img.height);  // the first frame gives the size
  const std::uint8_t* data = img.rgb.data();
  std::size_t left = img.rgb.size();
  while (left > 0) {
    wait_writable();
    const ssize_t w = ::write(fd_, data, left);
    if (w < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (w <= 0) throw std::runtime_error("video: ffmpeg stopped taking frames (see " + log_.string() + ")");
    data += w;
    left -= static_cast<std::size_t>(w);
  }
}

void FfmpegPipe::close() {
  if (pid_ < 0) return;
  ::close(fd_);
  fd_ = -1;
  const int status = wait_for_exit();
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    temp_.discard();
    throw std::runtime_error("video: ffmpeg failed (" + describe_status(status) + "; see " + log_.string() + ")");
  }
  temp_.commit();
  std::error_code ec;
  fs::remove(log_, ec);
}

void FfmpegPipe::wait_writable() {
  for (;;) {
    if (stop_asked()) stop();
    pollfd p{.fd = fd_, .events = POLLOUT, .revents = 0};
    const int ready = ::poll(&p, 1, static_cast<int>(wait_slice.count()));
    if (ready > 0) return;  // room in the pipe, or a broken one: the write tells which
    if (ready < 0 && errno != EINTR) throw std::runtime_error("video: cannot wait for ffmpeg: " + std::string(std::strerror(errno)));
  }
}

int FfmpegPipe::wait_for_exit() {
  for (;;) {
    int status = 0;
    const pid_t done = ::waitpid(pid_, &status, WNOHANG);
    if (done == pid_) return status;
    if (done < 0 && errno != EINTR) throw std::runtime_error("video: cannot wait for ffmpeg: " + std::string(std::strerror(errno)));
    if (stop_asked()) stop();
    std::this_thread::sleep_for(wait_slice);
  }
}

bool FfmpegPipe::stop_asked() const {
  return stop::requested() || (cancelled_ != nullptr && cancelled_->load(std::memory_order_relaxed));
}

void FfmpegPipe::stop() {
  kill_encoder();
  temp_.discard();
  throw Stopped();
}

void FfmpegPipe::kill_encoder() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (pid_ < 0) return;
  ::kill(-pid_, SIGKILL);  // the group: a wrapper script's children go with it
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
}

void FfmpegPipe::start(std::int32_t width, std::int32_t height) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("video: cannot create a pipe to ffmpeg");
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const std::string fps = std::to_string(def_.fps), crf = std::to_string(def_.video_crf);
  std::vector<std::string> args = {ffmpeg_.string(), "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-r", fps,
                                   "-i", "pipe:0", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   "-c:v", "libx264", "-preset", def_.video_preset, "-crf", crf,
                                   "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4",
                                   temp_.temp().string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  // its own process group (the terminal's Ctrl-C is vipro's to act on), no signal blocked (this
  // thread blocks SIGPIPE, and a mask is inherited) and the stop signals at their default action
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t none, defaults;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  sigemptyset(&defaults);
  for (int s : {SIGINT, SIGTERM, SIGPIPE}) sigaddset(&defaults, s);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  const int rc = posix_spawn(&pid_, args[0].c_str(), &fa, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    throw std::runtime_error("video: cannot start ffmpeg: " + std::string(std::strerror(rc)));
  }
  fd_ = fds[1];
  ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);  // a full pipe returns EAGAIN, and the poll waits
}

}  // namespace vipro::render
