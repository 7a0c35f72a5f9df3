#pragma once
// Renderer: off-screen MuJoCo rendering of a Simulator's world and vehicle, with overlays (paths,
// lidar hits, map cells, funnel, tunnel, status text) drawn as extra scene geometry.
//
// Rendering never changes the simulation: the Renderer keeps its own copy of the model (with
// render-only settings: off-screen size, ground grid spacing, multisampling) and its own mjData,
// into which it copies the simulator's state before each frame (mj_copyData). mjv_updateScene
// takes a non-const mjData*, so it only ever sees that copy.
//
// Cameras (RenderConfig::camera):
//   chase  behind the vehicle along its heading, chase_distance back and chase_height up,
//          looking at the vehicle; moved in along the line of sight, smoothly in sim time, while
//          a world geom would hide the vehicle (sim/chase_camera.h)
//   top    straight down on the top-view box (top_view_min/max, default the world's fly-away
//          box), x to the right and y up in the image
//   fixed  from fixed_pos looking at fixed_lookat
// Overlay colours: planned path green, flown path blue, lidar hits red, occupied cells grey,
// funnel translucent yellow, tunnel translucent cyan, goal magenta. Made cheap for a software
// rasteriser: polylines are thin square bars, points small boxes, occupied cells merged into runs
// along x (one flat box per run), tube capsules at least a diameter long. Beyond
// max_overlay_geoms every layer is decimated by the same factor (polylines keep their ends).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/render/video_writer.h"
#include "sim/scenario/render_config.h"

struct mjModel_;
struct mjData_;

namespace quadloop::sim {

class Simulator;
class RenderContext;
class ChaseCamera;

/// What to draw on top of the world, world frame, m. Empty members draw nothing.
struct RenderOverlay {
  std::vector<Eigen::Vector3d> planned_path;    // polyline of the planned trajectory, m
  std::vector<Eigen::Vector3d> flown_path;      // polyline of the flown CoM positions, m
  std::vector<Eigen::Vector3d> lidar_hits;      // end points of beams that hit, m
  std::vector<Eigen::Vector3d> fov_fan;         // closed polyline of the lidar's field of view
                                                // (origin, arc, origin), m; empty: none
  std::vector<Eigen::Vector3d> occupied_cells;  // centres of occupied map cells, m
  double cell_size = 0.1;                       // m, side of a map cell (> 0)
  std::vector<Eigen::Vector3d> funnel_centres;  // centre line of the tracking funnel, m
  std::vector<double> funnel_radii;             // m, funnel radius at each centre (same size)
  std::vector<Eigen::Vector3d> tunnel_centres;  // centre line of the collision-cost tunnel, m
  double tunnel_radius = 0.0;                   // m, tunnel radius (> 0 to draw it)
  std::optional<Eigen::Vector3d> goal;          // mission goal, m
  std::string planner_status;                   // e.g. "success", shown in the text panel
  std::string text;                             // extra lines for the text panel ('\n')
};

/// Wall time of the parts of the last Render()/Draw()/ReadFrame(), ms.
struct RenderTiming {
  double copy_state_ms = 0.0;    // mj_copyData of the simulator's state
  double update_scene_ms = 0.0;  // mjv_updateScene + overlay geoms
  double render_ms = 0.0;        // mjr_render + text + glFinish
  double readback_ms = 0.0;      // mjr_readPixels + vertical flip
};

class Renderer {
 public:
  /// Creates the GL context (config.backend) and MuJoCo's render context for `sim`'s model.
  /// `sim` must outlive the Renderer. Throws UserError if the back end is missing or fails,
  /// std::invalid_argument if `config` is invalid.
  Renderer(const Simulator& sim, const RenderConfig& config);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws the simulator's current state with `overlay` and reads it into `frame` (resized to
  /// width x height, top row first). Equals Draw() then ReadFrame().
  void Render(const RenderOverlay& overlay, Frame* frame);
  /// Draws into the off-screen buffer and waits for the GL to finish (no readback).
  void Draw(const RenderOverlay& overlay);
  /// Reads the last drawn image into `frame`.
  void ReadFrame(Frame* frame);

  /// Pixel (column, row from the top, continuous: pixel centres at +0.5) where the world point
  /// p_W appears in the last drawn image; nullopt if it is behind the camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_W) const;
  /// Position of the camera of the last drawn image, world, m.
  Eigen::Vector3d CameraPosition() const;

  const RenderConfig& config() const { return config_; }
  const RenderContext& context() const { return *context_; }
  const RenderTiming& timing() const { return timing_; }
  /// Overlay geoms in the last frame, and how many were left out (decimation, scene capacity).
  int overlay_geoms() const { return overlay_geoms_; }
  int overlay_geoms_dropped() const { return overlay_dropped_; }
  /// Capacity of the scene, geoms (model geoms + max_overlay_geoms + margin).
  int scene_capacity() const;

 private:
  struct Impl;
  void UpdateCamera();
  void AddOverlay(const RenderOverlay& overlay);
  std::string StatusText(const RenderOverlay& overlay, std::string* values) const;

  const Simulator& sim_;
  RenderConfig config_;
  std::unique_ptr<RenderContext> context_;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<ChaseCamera> chase_;  // camera == CameraKind::kChase only
  RenderTiming timing_;
  int overlay_geoms_ = 0;
  int overlay_dropped_ = 0;
};

}  // namespace quadloop::sim
