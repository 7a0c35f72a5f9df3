#include "sim/render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "config/check.h"
#include "sim/scenario/errors.h"

extern char** environ;

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;

// Producer/consumer queue of frames with one worker thread. Frame buffers are recycled so a
// steady stream allocates nothing. The worker's first exception is kept: later Push() calls and
// Finish() rethrow it.
class FrameQueue {
 public:
  FrameQueue(int capacity, std::function<void(const Frame&)> consume)
      : capacity_(capacity < 1 ? 1 : capacity), consume_(std::move(consume)) {
    worker_ = std::thread([this] { Run(); });
  }
  ~FrameQueue() {
    try {
      Finish();
    } catch (...) {
      // Reported by an explicit Finish(); a destructor must not throw.
    }
  }

  void Push(const Frame& frame) {
    std::unique_lock<std::mutex> lock(mu_);
    space_.wait(lock, [&] { return static_cast<int>(queue_.size()) < capacity_ || error_; });
    if (error_) std::rethrow_exception(error_);
    QUADLOOP_CHECK(!finished_, "FrameQueue: Push after Finish");
    Frame slot;
    if (!free_.empty()) {
      slot = std::move(free_.back());
      free_.pop_back();
    }
    slot.width = frame.width;
    slot.height = frame.height;
    slot.time = frame.time;
    slot.rgb.assign(frame.rgb.begin(), frame.rgb.end());
    queue_.push_back(std::move(slot));
    ++pushed_;
    ready_.notify_one();
  }

  void Finish() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      finished_ = true;
      ready_.notify_one();
    }
    if (worker_.joinable()) worker_.join();
    std::lock_guard<std::mutex> lock(mu_);
    if (error_ && !error_reported_) {
      error_reported_ = true;
      std::rethrow_exception(error_);
    }
  }

  std::int64_t pushed() const {
    std::lock_guard<std::mutex> lock(mu_);
    return pushed_;
  }

 private:
  void Run() {
    // A dead ffmpeg must surface as EPIPE from write(), not kill the process with SIGPIPE: the
    // signal a write raises goes to the writing thread, so blocking it here is enough.
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    for (;;) {
      Frame frame;
      {
        std::unique_lock<std::mutex> lock(mu_);
        ready_.wait(lock, [&] { return !queue_.empty() || finished_; });
        if (queue_.empty()) return;
        frame = std::move(queue_.front());
        queue_.pop_front();
      }
      try {
        consume_(frame);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu_);
        error_ = std::current_exception();
        queue_.clear();
        space_.notify_all();
        return;
      }
      std::lock_guard<std::mutex> lock(mu_);
      free_.push_back(std::move(frame));
      space_.notify_one();
    }
  }

  const int capacity_;
  std::function<void(const Frame&)> consume_;
  mutable std::mutex mu_;
  std::condition_variable ready_;  // a frame was queued, or Finish()
  std::condition_variable space_;  // a slot was freed, or the worker failed
  std::deque<Frame> queue_;
  std::vector<Frame> free_;
  bool finished_ = false;
  std::exception_ptr error_;
  bool error_reported_ = false;
  std::int64_t pushed_ = 0;
  std::thread worker_;
};

std::string LastLines(const std::string& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> tail;
  std::string line;
  while (std::getline(in, line)) {
    tail.push_back(line);
    if (static_cast<int>(tail.size()) > lines) tail.pop_front();
  }
  std::string out;
  for (const std::string& l : tail) out += (out.empty() ? "" : " | ") + l;
  return out.empty() ? "(no output)" : out;
}

std::string FormatDouble(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << v;
  return s.str();
}

void CheckFrameSize(const Frame& frame, int width, int height, const char* who) {
  if (frame.width != width || frame.height != height ||
      frame.rgb.size() != static_cast<std::size_t>(width) * height * 3) {
    throw std::invalid_argument(std::string(who) + ": frame " + std::to_string(frame.width) + "x" +
                                std::to_string(frame.height) + " (" +
                                std::to_string(frame.rgb.size()) + " bytes): allowed " +
                                std::to_string(width) + "x" + std::to_string(height) + " RGB");
  }
}

void PutU32(std::vector<std::uint8_t>* out, std::uint32_t v) {
  out->push_back(static_cast<std::uint8_t>(v >> 24));
  out->push_back(static_cast<std::uint8_t>(v >> 16));
  out->push_back(static_cast<std::uint8_t>(v >> 8));
  out->push_back(static_cast<std::uint8_t>(v));
}

void PutChunk(std::vector<std::uint8_t>* out, const char type[4], const std::uint8_t* data,
              std::size_t size) {
  PutU32(out, static_cast<std::uint32_t>(size));
  const std::size_t start = out->size();
  out->insert(out->end(), type, type + 4);
  out->insert(out->end(), data, data + size);
  const uLong crc = crc32(0L, out->data() + start, static_cast<uInt>(size + 4));
  PutU32(out, static_cast<std::uint32_t>(crc));
}

}  // namespace

std::string FindOnPath(const std::string& program) {
  if (program.find('/') != std::string::npos) {
    return ::access(program.c_str(), X_OK) == 0 ? program : "";
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + program;
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
// PNG

void WritePng(const std::string& path, const Frame& frame, int zlib_level) {
  CheckFrameSize(frame, frame.width, frame.height, "WritePng");
  // Scanlines with filter type 0 (none): one leading byte per row.
  const std::size_t row_bytes = static_cast<std::size_t>(frame.width) * 3;
  std::vector<std::uint8_t> raw((row_bytes + 1) * frame.height);
  for (int r = 0; r < frame.height; ++r) {
    std::uint8_t* dst = raw.data() + r * (row_bytes + 1);
    dst[0] = 0;
    std::memcpy(dst + 1, frame.rgb.data() + r * row_bytes, row_bytes);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<std::uint8_t> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()),
                zlib_level) != Z_OK) {
    throw UserError("PNG " + path + ": zlib compression failed");
  }
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> ihdr;
  PutU32(&ihdr, static_cast<std::uint32_t>(frame.width));
  PutU32(&ihdr, static_cast<std::uint32_t>(frame.height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, filter 0, no interlace
  PutChunk(&png, "IHDR", ihdr.data(), ihdr.size());
  PutChunk(&png, "IDAT", packed.data(), packed_size);
  PutChunk(&png, "IEND", nullptr, 0);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  if (!out) throw UserError("PNG " + path + ": cannot write the file");
}

class PngFrameWriter::Impl {
 public:
  Impl(const std::string& dir, int queue_frames)
      : dir_(dir), queue_(queue_frames, [this](const Frame& f) { Consume(f); }) {}

  void Consume(const Frame& frame) {
    std::ostringstream name;
    name << "frame_" << std::setw(6) << std::setfill('0') << index_++ << ".png";
    WritePng((fs::path(dir_) / name.str()).string(), frame);
  }

  std::string dir_;
  std::int64_t index_ = 0;  // worker thread only
  int width_ = -1, height_ = -1;
  bool closed_ = false;
  FrameQueue queue_;  // last: its worker uses the members above
};

PngFrameWriter::PngFrameWriter(const std::string& dir, int queue_frames) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw UserError("frames directory " + dir + ": cannot create it: " + ec.message());
  }
  impl_ = std::make_unique<Impl>(dir, queue_frames);
}

PngFrameWriter::~PngFrameWriter() {
  try {
    Close();
  } catch (...) {
    // Close() reports errors to callers that want them.
  }
}

void PngFrameWriter::Write(const Frame& frame) {
  QUADLOOP_CHECK(!impl_->closed_, "PngFrameWriter: Write after Close");
  if (impl_->width_ < 0) {
    impl_->width_ = frame.width;
    impl_->height_ = frame.height;
  }
  CheckFrameSize(frame, impl_->width_, impl_->height_, "PngFrameWriter");
  impl_->queue_.Push(frame);
}

void PngFrameWriter::Close() {
  if (impl_->closed_) return;
  impl_->closed_ = true;
  impl_->queue_.Finish();
}

std::int64_t PngFrameWriter::frames_written() const { return impl_->queue_.pushed(); }

// ---------------------------------------------------------------------------------------------
// MP4 through ffmpeg

class Mp4Writer::Impl {
 public:
  Impl(const std::string& path, const VideoOptions& options) : options_(options) {
    const std::string ffmpeg = FindOnPath("ffmpeg");
    if (ffmpeg.empty()) {
      throw UserError("video " + path +
                      ": the ffmpeg program is not on PATH (install ffmpeg, e.g. apt-get install "
                      "ffmpeg), or write PNG frames instead");
    }
    const fs::path parent = fs::absolute(path).parent_path();
    if (!fs::is_directory(parent)) {
      throw UserError("video " + path + ": directory " + parent.string() + " does not exist");
    }
    log_path_ = path + ".ffmpeg.log";
    const int log_fd = ::open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) {
      throw UserError("video " + path + ": cannot create " + log_path_ + ": " +
                      std::strerror(errno));
    }
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      ::close(log_fd);
      throw UserError(std::string("video: pipe failed: ") + std::strerror(errno));
    }
    const std::string size = std::to_string(options.width) + "x" + std::to_string(options.height);
    std::vector<std::string> args = {ffmpeg,      "-hide_banner",
                                     "-nostdin",  "-loglevel",
                                     "error",     "-y",
                                     "-f",        "rawvideo",
                                     "-pix_fmt",  "rgb24",
                                     "-s",        size,
                                     "-r",        FormatDouble(options.fps),
                                     "-i",        "-",
                                     "-c:v",      "libx264",
                                     "-preset",   options.preset,
                                     "-crf",      std::to_string(options.crf),
                                     "-threads",  std::to_string(options.threads),
                                     "-pix_fmt",  "yuv420p",
                                     "-movflags", "+faststart",
                                     path};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    // dup2 clears close-on-exec on the targets; the originals close at exec.
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, log_fd, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
    const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    ::close(log_fd);
    if (rc != 0) {
      ::close(fds[1]);
      pid_ = -1;
      throw UserError("video " + path + ": cannot start " + ffmpeg + ": " + std::strerror(rc));
    }
    pipe_fd_ = fds[1];
    path_ = path;
    queue_ =
        std::make_unique<FrameQueue>(options.queue_frames, [this](const Frame& f) { Consume(f); });
  }

  ~Impl() {
    // Normally Close() ran; otherwise stop ffmpeg without waiting for a clean file.
    queue_.reset();
    if (pipe_fd_ >= 0) ::close(pipe_fd_);
    if (pid_ > 0) {
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }

  void Consume(const Frame& frame) {
    const std::uint8_t* p = frame.rgb.data();
    std::size_t left = frame.rgb.size();
    while (left > 0) {
      const ssize_t n = ::write(pipe_fd_, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw UserError("video " + path_ + ": ffmpeg stopped reading frames (" +
                        std::strerror(errno) + "): " + LastLines(log_path_, 5));
      }
      p += n;
      left -= static_cast<std::size_t>(n);
    }
  }

  void Close() {
    if (closed_) return;
    closed_ = true;
    std::exception_ptr queue_error;
    try {
      queue_->Finish();
    } catch (...) {
      queue_error = std::current_exception();
    }
    ::close(pipe_fd_);
    pipe_fd_ = -1;
    int status = 0;
    const pid_t pid = pid_;
    pid_ = -1;
    if (::waitpid(pid, &status, 0) != pid) {
      throw UserError("video " + path_ + ": waiting for ffmpeg failed: " + std::strerror(errno));
    }
    if (queue_error) std::rethrow_exception(queue_error);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      throw UserError("video " + path_ + ": ffmpeg failed (status " + std::to_string(status) +
                      "): " + LastLines(log_path_, 5));
    }
    std::error_code ec;
    fs::remove(log_path_, ec);
  }

  VideoOptions options_;
  std::string path_;
  std::string log_path_;
  pid_t pid_ = -1;
  int pipe_fd_ = -1;
  bool closed_ = false;
  std::unique_ptr<FrameQueue> queue_;
};

Mp4Writer::Mp4Writer(const std::string& path, const VideoOptions& options) : path_(path) {
  if (options.width <= 0 || options.height <= 0 || options.width % 2 || options.height % 2) {
    throw UserError("video " + path + ": size " + std::to_string(options.width) + "x" +
                    std::to_string(options.height) + ": allowed even width and height > 0");
  }
  if (!(options.fps > 0.0)) {
    throw UserError("video " + path + ": fps " + FormatDouble(options.fps) + ": allowed > 0");
  }
  impl_ = std::make_unique<Impl>(path, options);
}

Mp4Writer::~Mp4Writer() {
  try {
    if (impl_) impl_->Close();
  } catch (...) {
    // Close() reports errors to callers that want them.
  }
}

void Mp4Writer::Write(const Frame& frame) {
  QUADLOOP_CHECK(!impl_->closed_, "Mp4Writer: Write after Close");
  CheckFrameSize(frame, impl_->options_.width, impl_->options_.height, "Mp4Writer");
  impl_->queue_->Push(frame);
}

void Mp4Writer::Close() { impl_->Close(); }

std::int64_t Mp4Writer::frames_written() const { return impl_->queue_->pushed(); }

}  // namespace quadloop::sim
