#pragma once
// Frame sinks for rendered images: an H.264 MP4 written by an `ffmpeg` child process fed raw RGB
// through a pipe, and a directory of PNG files (zlib). Both encode on their own worker thread
// behind a small bounded queue, so encoding overlaps the rendering of the next frames; Write()
// blocks only when the queue is full.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace quadloop::sim {

/// An RGB image, 8 bits per channel, rows top to bottom, no padding.
struct Frame {
  int width = 0;                  // px
  int height = 0;                 // px
  std::vector<std::uint8_t> rgb;  // width * height * 3 bytes, row 0 is the top row
  double time = 0.0;              // s, simulated time the frame shows

  const std::uint8_t* Pixel(int col, int row) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(row) * width + col);
  }
};

/// Where frames go. Write() takes frames of one size; Close() flushes and reports failures
/// (also called by the destructor, which swallows errors: call Close() to see them).
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// Queues a copy of `frame`. Throws UserError if the sink has failed (e.g. ffmpeg died) or
  /// std::invalid_argument if the frame size differs from the sink's.
  virtual void Write(const Frame& frame) = 0;
  /// Waits for every queued frame to be written. Throws UserError on failure. Idempotent.
  virtual void Close() = 0;
  /// Frames accepted so far.
  virtual std::int64_t frames_written() const = 0;
};

/// Options of the H.264 encoder (x264 through ffmpeg).
struct VideoOptions {
  int width = 1280;                  // px, even
  int height = 720;                  // px, even
  double fps = 30.0;                 // frames per second
  std::string preset = "ultrafast";  // x264 preset
  int crf = 23;                      // x264 constant rate factor
  int threads = 1;                   // encoder threads (0: ffmpeg decides)
  int queue_frames = 4;              // frames buffered between renderer and encoder, >= 1
};

/// MP4 (H.264, yuv420p) through `ffmpeg -f rawvideo -pix_fmt rgb24 ... -i - -c:v libx264`.
/// The constructor starts ffmpeg; throws UserError if ffmpeg is not on PATH, cannot start, or the
/// output directory does not exist. ffmpeg's messages go to `<path>.ffmpeg.log` (removed after a
/// clean Close()); a failure message quotes its last lines.
class Mp4Writer final : public FrameSink {
 public:
  Mp4Writer(const std::string& path, const VideoOptions& options);
  ~Mp4Writer() override;
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  void Write(const Frame& frame) override;
  void Close() override;
  std::int64_t frames_written() const override;
  const std::string& path() const { return path_; }

 private:
  class Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

/// PNG files `<dir>/frame_000000.png`, ... (8-bit RGB, zlib level 1). Creates `dir`. Throws
/// UserError if the directory cannot be created or a file cannot be written.
class PngFrameWriter final : public FrameSink {
 public:
  PngFrameWriter(const std::string& dir, int queue_frames = 4);
  ~PngFrameWriter() override;
  PngFrameWriter(const PngFrameWriter&) = delete;
  PngFrameWriter& operator=(const PngFrameWriter&) = delete;

  void Write(const Frame& frame) override;
  void Close() override;
  std::int64_t frames_written() const override;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/// Encodes `frame` as a PNG file (8-bit RGB). Throws UserError if the file cannot be written.
void WritePng(const std::string& path, const Frame& frame, int zlib_level = 1);

/// Absolute path of `program` found on PATH, or empty.
std::string FindOnPath(const std::string& program);

}  // namespace quadloop::sim
