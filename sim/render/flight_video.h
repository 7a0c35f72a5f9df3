#pragma once
// FlightVideo: renders a closed-loop flight every 1/fps of simulated time, with the planner's and
// controller's state drawn in, into an MP4 and/or PNG frames. Reads the loop only: the flight is
// the same with and without it.
#include <memory>
#include <string>
#include <vector>

#include "sim/loop/closed_loop.h"
#include "sim/render/renderer.h"
#include "sim/render/video_writer.h"

namespace quadloop::sim {

struct LidarScan;

/// The planar lidar's field of view in `scan` as a closed polyline for RenderOverlay::fov_fan:
/// the sensor, 17 points 2.5 m out along beams spread over the fan, the sensor again; empty for a
/// 360 degree or 3-D sensor.
std::vector<Eigen::Vector3d> FovFan(const ClosedLoop& loop, const LidarScan& scan);

class FlightVideo {
 public:
  /// mp4_path and/or frames_dir (empty: not written). Throws UserError (back end, ffmpeg, paths).
  FlightVideo(const ClosedLoop& loop, const RenderConfig& config, const std::string& mp4_path,
              const std::string& frames_dir);
  ~FlightVideo();
  /// Call after every physics step: renders when a frame is due.
  void OnStep(const ClosedLoop& loop);
  /// Flushes the encoders; throws UserError if one failed.
  void Close();
  int frames() const { return frames_; }

 private:
  RenderOverlay Overlay(const ClosedLoop& loop) const;

  RenderConfig config_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<Mp4Writer> mp4_;
  std::unique_ptr<PngFrameWriter> png_;
  Frame frame_;
  int frames_ = 0;
};

}  // namespace quadloop::sim
