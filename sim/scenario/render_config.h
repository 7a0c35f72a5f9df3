#pragma once
// RenderConfig: the `render:` settings of the off-screen renderer (sim/render/renderer.h) and of
// the video it writes (sim/render/video_writer.h). Plain struct; keys declared once in Serialize
// (config/param.h), ranges enforced by Validate(). Defaults: 1280x720 at 30 fps, chase camera,
// fast quality, every overlay on.
#include <Eigen/Core>
#include <string>

#include "config/param.h"

namespace quadloop::sim {

/// `render.backend`: the OpenGL back end (sim/render/render_context.h).
enum class RenderBackend {
  kAuto,    // egl if it works here, else osmesa
  kOsmesa,  // Mesa's off-screen library, software rasteriser
  kEgl,     // EGL on Mesa's surfaceless platform
};
inline const auto& EnumNames(RenderBackend) {
  static constexpr config::EnumName<RenderBackend> kNames[] = {{RenderBackend::kAuto, "auto"},
                                                               {RenderBackend::kOsmesa, "osmesa"},
                                                               {RenderBackend::kEgl, "egl"}};
  return kNames;
}

/// `render.camera`: where the picture is taken from (sim/render/renderer.h).
enum class CameraKind {
  kChase,  // behind the vehicle, moving in when a world geom would hide it
  kTop,    // straight down on [top_view_min, top_view_max]
  kFixed,  // at fixed_pos looking at fixed_lookat
};
inline const auto& EnumNames(CameraKind) {
  static constexpr config::EnumName<CameraKind> kNames[] = {
      {CameraKind::kChase, "chase"}, {CameraKind::kTop, "top"}, {CameraKind::kFixed, "fixed"}};
  return kNames;
}

/// `render.quality`: software-friendly or MuJoCo's defaults.
enum class RenderQuality { kFast, kNice };
inline const auto& EnumNames(RenderQuality) {
  static constexpr config::EnumName<RenderQuality> kNames[] = {{RenderQuality::kFast, "fast"},
                                                               {RenderQuality::kNice, "nice"}};
  return kNames;
}

struct RenderConfig {
  RenderBackend backend = RenderBackend::kAuto;
  int width = 1280;
  int height = 720;
  double fps = 30.0;
  CameraKind camera = CameraKind::kChase;
  double chase_distance = 3.0;
  double chase_height = 1.5;
  Eigen::Vector3d fixed_pos{20.0, -24.0, 16.0};
  Eigen::Vector3d fixed_lookat{20.0, 0.0, 0.0};
  Eigen::Vector3d top_view_min{Eigen::Vector3d::Zero()};
  Eigen::Vector3d top_view_max{Eigen::Vector3d::Zero()};
  RenderQuality quality = RenderQuality::kFast;
  std::string video_preset = "ultrafast";
  int video_crf = 23;
  int video_threads = 1;
  bool show_planned_path = true;
  bool show_flown_path = true;
  bool show_lidar_hits = true;
  bool show_fov = true;
  bool show_map = true;
  bool show_funnel = true;
  bool show_tunnel = true;
  bool show_text = true;
  int max_overlay_geoms = 15000;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("backend", &backend, {"", "", "OpenGL back end (auto: egl, then osmesa)"});
    a->Visit("width", &width, {"px", "even [16, 4096]", "H.264 yuv420p needs even sizes"});
    a->Visit("height", &height, {"px", "even [16, 4096]", ""});
    a->Visit("fps", &fps,
             {"1/s", "(0, 240]", "frames per second of simulated time and of the video"});
    a->Visit("camera", &camera);
    a->Visit("chase_distance", &chase_distance,
             {"m", "(0, 100]", "horizontal distance behind the vehicle"});
    a->Visit("chase_height", &chase_height, {"m", "[-100, 100]", "height above the vehicle"});
    a->Visit("fixed_pos", &fixed_pos, {"m", "", "world; the fixed camera's position"});
    a->Visit("fixed_lookat", &fixed_lookat,
             {"m", "", "world; the point it looks at, != fixed_pos"});
    a->Visit("top_view_min", &top_view_min,
             {"m", "",
              "world; [x, y] extents of the top view (z ignored); equal to top_view_max: the "
              "world's fly-away box (quadloop_bounds numerics)"});
    a->Visit("top_view_max", &top_view_max,
             {"m", "", "world; x and y > top_view_min's, or equal to it (automatic)"});
    a->Visit("quality", &quality,
             {"", "",
              "fast: no shadows, reflections, skybox or multisampling, the headlight only, coarse "
              "ground grid (60+ fps at 640x480 on 2 software cores); nice: MuJoCo's defaults "
              "(several times slower)"});
    a->Visit("video_preset", &video_preset,
             {"", "ultrafast | superfast | veryfast | faster | fast | medium",
              "x264 preset; ultrafast costs about half the CPU of veryfast (6 vs 11 ms per "
              "640x480 frame here) for larger files"});
    a->Visit("video_crf", &video_crf,
             {"", "[0, 51]", "x264 constant rate factor (lower: better quality)"});
    a->Visit("video_threads", &video_threads,
             {"", "[0, 16]", "ffmpeg encoder threads (0: ffmpeg decides)"});
    a->Visit("show_planned_path", &show_planned_path,
             {"", "", "green: the active planned trajectory"});
    a->Visit("show_flown_path", &show_flown_path, {"", "", "blue: the path flown so far"});
    a->Visit("show_lidar_hits", &show_lidar_hits, {"", "", "red: the latest lidar hits"});
    a->Visit(
        "show_fov", &show_fov,
        {"", "", "orange fan: the planar lidar's field of view (lidar.fov_deg < 360), 2.5 m deep"});
    a->Visit("show_map", &show_map, {"", "", "grey: occupied cells of the built map"});
    a->Visit("show_funnel", &show_funnel,
             {"", "", "yellow tube: the funnel bound around the reference"});
    a->Visit("show_tunnel", &show_tunnel,
             {"", "", "cyan tube: the collision-cost planner's tunnel"});
    a->Visit("show_text", &show_text, {"", "", "time, speed, wind speed, planner status"});
    a->Visit("max_overlay_geoms", &max_overlay_geoms,
             {"", "[0, 100000]", "overlay geoms beyond this are decimated"});
  }

  /// Throws std::invalid_argument "<key>: <value>: allowed <range>".
  void Validate() const {
    using config::FailValue;
    using config::FormatValue;
    config::CheckParams(*this);
    if ((fixed_lookat - fixed_pos).norm() < 1e-6) {
      FailValue("fixed_lookat", FormatValue(fixed_lookat), "finite and != fixed_pos");
    }
    const bool top_auto = top_view_min == top_view_max;
    if (!top_auto &&
        !(top_view_max.x() > top_view_min.x() && top_view_max.y() > top_view_min.y())) {
      FailValue("top_view_max", FormatValue(top_view_max),
                "x and y > top_view_min's (or equal to top_view_min: automatic)");
    }
  }
};

}  // namespace quadloop::sim
