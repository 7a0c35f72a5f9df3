// Rendering a flight never changes it: the summary is the same with and without video. The chase
// camera keeps the vehicle in view over the default corridor flight.
#include "sim/render/flight_video.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>

#include "sim/scenario/config.h"
#include "sim/sensors/lidar.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

TEST(FlightVideoTest, SummaryIsIdenticalWithAndWithoutRendering) {
  const std::vector<std::string> sets = {"world=worlds/single_obstacle.xml",
                                         "wind.model=dryden",
                                         "wind.preset=mil_light_15kt",
                                         "wind.mean_profile=false",
                                         "render.width=160",
                                         "render.height=120",
                                         "render.fps=10"};
  const ScenarioConfig config = LoadScenario(DefaultConfigPath(), sets);
  const FlightSummary plain = ClosedLoop(config).Run();

  const auto dir = test::TempDir("flight_video");
  ClosedLoop loop(config);
  FlightVideo video(loop, config.render, (dir / "f.mp4").string(), "");
  loop.on_step = [&video](const ClosedLoop& l) { video.OnStep(l); };
  const FlightSummary rendered = loop.Run();
  video.Close();

  EXPECT_GT(video.frames(), 10);
  EXPECT_EQ(rendered.outcome, plain.outcome);
  EXPECT_EQ(rendered.sim_time_s, plain.sim_time_s);
  EXPECT_EQ(rendered.path_length_m, plain.path_length_m);
  EXPECT_EQ(rendered.min_clearance_m, plain.min_clearance_m);
  EXPECT_EQ(rendered.tracking_error_rms_m, plain.tracking_error_rms_m);
  EXPECT_EQ(rendered.tracking_error_max_m, plain.tracking_error_max_m);
  EXPECT_EQ(rendered.replans, plain.replans);
  // The video holds one frame per 1/fps of simulated time.
  const test::CommandResult probe = [&] {
    test::CommandResult r;
    const std::string cmd =
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
        "stream=nb_read_frames,width,height -of csv=p=0 " +
        (dir / "f.mp4").string() + " 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    char buf[256];
    while (p && std::fgets(buf, sizeof(buf), p)) r.output += buf;
    r.status = p ? ::pclose(p) : -1;
    return r;
  }();
  EXPECT_EQ(probe.output, "160,120," + std::to_string(video.frames()) + "\n");
}

// The vehicle painted opaque violet (kVehicleRgba): nothing else in the corridor has that hue (grey
// walls and floor, orange pillars, red obstacles, red lidar hits, white text); lit or in shade it
// has blue above red and red well above green. The test checks that nothing outside the
// vehicle's image matches.
constexpr const char* kVehicleRgba = "0.6 0.1 1 1";
bool IsVehicleViolet(const std::uint8_t* px) {
  const int r = px[0], g = px[1], b = px[2];
  return b > 60 && b > 1.1 * r && r > 1.8 * g;
}

// models/pelican.xml with every rgba replaced by kVehicleRgba (appearance only: no mass or
// contact depends on it), written to `dir`.
std::string PaintedVehicle(const std::filesystem::path& dir) {
  std::ifstream in(std::string(QUADLOOP_SOURCE_DIR) + "/models/pelican.xml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string painted = std::regex_replace(text.str(), std::regex("rgba=\"[^\"]*\""),
                                                 std::string("rgba=\"") + kVehicleRgba + "\"");
  EXPECT_NE(painted, text.str());
  return test::WriteFile(dir / "pelican_violet.xml", painted);
}

// Pixels matching IsVehicleViolet inside the image box of the vehicle (a sphere of `radius` around
// the body origin projected along the world axes) and outside it.
struct VehicleMask {
  int inside = 0;
  int outside = 0;
};

VehicleMask CountVehiclePixels(const Frame& f, const Renderer& renderer, const Eigen::Vector3d& p,
                               double radius) {
  double x0 = f.width, x1 = 0.0, y0 = f.height, y1 = 0.0;
  for (int k = 0; k < 7; ++k) {
    Eigen::Vector3d q = p;
    if (k > 0) q[(k - 1) / 2] += (k % 2 == 1 ? radius : -radius);
    const std::optional<Eigen::Vector2d> px = renderer.Project(q);
    if (!px) continue;
    x0 = std::min(x0, px->x());
    x1 = std::max(x1, px->x());
    y0 = std::min(y0, px->y());
    y1 = std::max(y1, px->y());
  }
  VehicleMask m;
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      if (!IsVehicleViolet(f.Pixel(x, y))) continue;
      const bool in = x + 1 >= x0 - 2 && x <= x1 + 2 && y + 1 >= y0 - 2 && y <= y1 + 2;
      ++(in ? m.inside : m.outside);
    }
  }
  return m;
}

// Vehicle pixels that make a frame count as showing the vehicle: the opaque hull alone is about
// 1300 px from the wanted camera distance at 320x240.
constexpr int kVisiblePixels = 100;

// The default corridor flight rendered every 1/fps of sim time as FlightVideo does, with the
// lidar hits and the text panel. FlightVideo's other overlays are drawn through and around the
// vehicle (paths, funnel, goal marker), tint it, and are not obstacles of the camera: left out.

TEST(FlightVideoTest, ChaseCameraKeepsTheVehicleInViewOverTheCorridor) {
  const auto dir = test::TempDir("chase_camera");
  const ScenarioConfig config = LoadScenario(
      DefaultConfigPath(),
      {"model=\"" + PaintedVehicle(dir) + "\"", "render.width=320", "render.height=240"});
  ASSERT_EQ(config.render.camera, CameraKind::kChase);
  ClosedLoop loop(config);
  Renderer renderer(loop.simulator(), config.render);
  const int body = loop.simulator().vehicle_body();
  Frame frame;
  int frames = 0, visible = 0;
  long inside = 0, outside = 0;
  double max_step_m = 0.0;  // largest change of the camera distance between frames
  double last_distance = -1.0;
  loop.on_step = [&](const ClosedLoop& l) {
    if (l.simulator().time() + 1e-9 < frames / config.render.fps) return;
    RenderOverlay overlay;
    if (const LidarScan* scan = l.last_scan()) {
      for (const LidarBeam& b : scan->beams) {
        if (b.hit) overlay.lidar_hits.push_back(b.point_W);
      }
    }
    overlay.planner_status = l.planner_status();
    renderer.Render(overlay, &frame);
    const mjtNum* x = l.simulator().data()->xpos + 3 * body;
    const Eigen::Vector3d p(x[0], x[1], x[2]);
    const VehicleMask m = CountVehiclePixels(frame, renderer, p, 0.45);
    ++frames;
    inside += m.inside;
    outside += m.outside;
    if (m.inside >= kVisiblePixels) ++visible;
    const double distance = (renderer.CameraPosition() - p).norm();
    if (last_distance >= 0.0) max_step_m = std::max(max_step_m, std::abs(distance - last_distance));
    last_distance = distance;
  };
  const FlightSummary summary = loop.Run();
  const double fraction = static_cast<double>(visible) / frames;
  std::printf(
      "chase camera: vehicle visible in %d of %d frames (%.4f); mask pixels inside %ld, "
      "outside %ld; largest distance change per frame %.3f m\n",
      visible, frames, fraction, inside, outside, max_step_m);
  EXPECT_EQ(summary.outcome, Outcome::kGoal);
  EXPECT_GT(frames, 300);
  EXPECT_GE(fraction, 0.99);
  // No jumps: the camera distance changes by at most 12 % of the wanted 3.35 m between frames.
  EXPECT_LT(max_step_m, 0.4);
  // The mask is the vehicle's: almost nothing else in the corridor matches it.
  EXPECT_LT(outside, inside / 1000 + 1);
}

}  // namespace
}  // namespace quadloop::sim
