#include "sim/render/flight_video.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "planner/occupancy_grid.h"
#include "sim/sensors/lidar.h"
#include "sim/sensors/range_sensor.h"

namespace quadloop::sim {

FlightVideo::FlightVideo(const ClosedLoop& loop, const RenderConfig& config,
                         const std::string& mp4_path, const std::string& frames_dir)
    : config_(config) {
  renderer_ = std::make_unique<Renderer>(loop.simulator(), config_);
  if (!mp4_path.empty()) {
    VideoOptions vo;
    vo.width = config_.width;
    vo.height = config_.height;
    vo.fps = config_.fps;
    vo.preset = config_.video_preset;
    vo.crf = config_.video_crf;
    vo.threads = config_.video_threads;
    mp4_ = std::make_unique<Mp4Writer>(mp4_path, vo);
  }
  if (!frames_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(frames_dir, ec);
    png_ = std::make_unique<PngFrameWriter>(frames_dir);
  }
}

FlightVideo::~FlightVideo() = default;

std::vector<Eigen::Vector3d> FovFan(const ClosedLoop& loop, const LidarScan& scan) {
  const ScenarioConfig& c = loop.config();
  if (ResolveLidarModel(c.lidar.model, c.loop.planning_dim) != LidarModel::kPlanar) return {};
  if (c.lidar.fov_deg >= 360.0 || scan.beams.empty()) return {};
  constexpr double kDepthM = 2.5;
  constexpr int kArcSegments = 16;
  const int n = static_cast<int>(scan.beams.size());
  std::vector<Eigen::Vector3d> fan = {scan.p_WS};
  for (int k = 0; k <= kArcSegments; ++k) {
    const int i = n == 1 ? 0 : static_cast<int>(std::lround(double(k) * (n - 1) / kArcSegments));
    fan.push_back(scan.p_WS + kDepthM * scan.beams[static_cast<size_t>(i)].dir_W);
  }
  fan.push_back(scan.p_WS);
  return fan;
}

RenderOverlay FlightVideo::Overlay(const ClosedLoop& loop) const {
  RenderOverlay o;
  const double t = loop.simulator().time();
  // The active plan from now on, and the funnel as a tube around the reference: the worst-case
  // bound where it applies, else the predicted 3-sigma radius.
  const planner::Trajectory& traj = loop.trajectory();
  const double t0 = loop.trajectory_start();
  const FunnelAnalysis& funnel = loop.funnel();
  const double bound =
      funnel.bound_valid ? funnel.bound.radius_m : funnel.predicted.radius_3sigma_m;
  for (double tau = std::max(0.0, t - t0); tau <= traj.duration() + 1e-9; tau += 0.1) {
    const Eigen::Vector3d p = loop.ReferenceAt(traj, t0, t0 + tau).p_W;
    o.planned_path.push_back(p);
    o.funnel_centres.push_back(p);
    o.funnel_radii.push_back(bound);
  }
  o.flown_path = loop.flown_path();
  if (const LidarScan* scan = loop.last_scan()) {
    for (const LidarBeam& b : scan->beams) {
      if (b.hit) o.lidar_hits.push_back(b.point_W);
    }
    o.fov_fan = FovFan(loop, *scan);
  }
  const planner::OccupancyGrid& g = loop.map().grid();
  o.cell_size = g.resolution();
  const auto& data = g.data();
  for (int z = 0; z < g.size().z(); ++z) {
    for (int y = 0; y < g.size().y(); ++y) {
      for (int x = 0; x < g.size().x(); ++x) {
        const Eigen::Vector3i c(x, y, z);
        if (data[g.Index(c)] == planner::kOccupied) {
          Eigen::Vector3d p = g.CenterOf(c);
          if (g.dim() == 2) p.z() = 0.02;
          o.occupied_cells.push_back(p);
        }
      }
    }
  }
  if (loop.config().planner.variant == planner::PlannerVariant::kSearchCollisionCost) {
    o.tunnel_centres = o.planned_path;
    o.tunnel_radius = loop.config().planner.collision_cost.tunnel_radius;
  }
  o.goal = loop.simulator().mission_goal();
  o.planner_status = loop.planner_status();
  char text[160];
  std::snprintf(text, sizeof(text), "variant %s\ntracking error %.3f m (%s %.3f m)",
                config::NameOf(loop.config().planner.variant),
                (loop.simulator().TrueState().p_W - loop.reference().p_W).norm(),
                funnel.bound_valid ? "bound" : "3-sigma", bound);
  o.text = text;
  return o;
}

void FlightVideo::OnStep(const ClosedLoop& loop) {
  const double t = loop.simulator().time();
  if (t + 1e-9 < frames_ / config_.fps) return;
  renderer_->Render(Overlay(loop), &frame_);
  frame_.time = t;
  if (mp4_) mp4_->Write(frame_);
  if (png_) png_->Write(frame_);
  ++frames_;
}

void FlightVideo::Close() {
  if (mp4_) mp4_->Close();
  if (png_) png_->Close();
}

}  // namespace quadloop::sim
