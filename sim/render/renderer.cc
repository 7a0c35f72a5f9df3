#include "sim/render/renderer.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "sim/core/mujoco_ptr.h"
#include "sim/core/simulator.h"
#include "sim/render/chase_camera.h"
#include "sim/render/render_context.h"
#include "sim/scenario/errors.h"

namespace quadloop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
// Scene geoms beyond the model's and the overlay budget: sites, decor, MuJoCo's own extras.
constexpr int kSceneMargin = 1000;

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Rgba {
  float r, g, b, a;
};
constexpr Rgba kPlannedColour{0.10f, 0.90f, 0.25f, 1.0f};
constexpr Rgba kFlownColour{0.20f, 0.45f, 1.00f, 1.0f};
constexpr Rgba kLidarColour{1.00f, 0.10f, 0.10f, 1.0f};
constexpr Rgba kFovColour{1.00f, 0.55f, 0.00f, 1.0f};
constexpr Rgba kCellColour{0.55f, 0.55f, 0.60f, 1.0f};
constexpr Rgba kFunnelColour{1.00f, 0.85f, 0.10f, 0.25f};
constexpr Rgba kTunnelColour{0.10f, 0.90f, 0.95f, 0.15f};
constexpr Rgba kGoalColour{1.00f, 0.20f, 1.00f, 0.6f};

// Indices of the vertices of a tube's centre line kept so that consecutive ones are at least
// `spacing` apart (the first and the last always kept): translucent capsules much shorter than
// their radius overlap many times over, and blending is paid per layer.
std::vector<int> SpacedIndices(const std::vector<Eigen::Vector3d>& pts, double spacing) {
  std::vector<int> idx;
  const int n = static_cast<int>(pts.size());
  if (n == 0) return idx;
  idx.push_back(0);
  for (int i = 1; i < n - 1; ++i) {
    if ((pts[i] - pts[idx.back()]).norm() >= spacing) idx.push_back(i);
  }
  if (n > 1) idx.push_back(n - 1);
  return idx;
}

// Occupied cells merged into runs along x: cells with the same (y, z) whose x indices follow
// each other (or repeat) become one box: walls and obstacle outlines are long runs, and a
// software rasteriser pays per draw. Returns (centre, half size) per box.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> CellRuns(
    const std::vector<Eigen::Vector3d>& cells, double size, double thickness) {
  struct Key {
    long long ix, iy, iz;
  };
  std::vector<Key> keys;
  keys.reserve(cells.size());
  for (const Eigen::Vector3d& c : cells) {
    keys.push_back(
        {std::llround(c.x() / size), std::llround(c.y() / size), std::llround(c.z() / size)});
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.iz != b.iz) return a.iz < b.iz;
    if (a.iy != b.iy) return a.iy < b.iy;
    return a.ix < b.ix;
  });
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
  const double half = 0.45 * size;  // a small gap shows the cell size
  std::size_t i = 0;
  while (i < keys.size()) {
    std::size_t j = i;
    while (j + 1 < keys.size() && keys[j + 1].iz == keys[i].iz && keys[j + 1].iy == keys[i].iy &&
           keys[j + 1].ix <= keys[j].ix + 1) {
      ++j;
    }
    const double x0 = keys[i].ix * size, x1 = keys[j].ix * size;
    boxes.push_back({Eigen::Vector3d(0.5 * (x0 + x1), keys[i].iy * size, keys[i].iz * size),
                     Eigen::Vector3d(0.5 * (x1 - x0) + half, half, thickness)});
    i = j + 1;
  }
  return boxes;
}

// Indices 0 = first, ..., last = n-1 of at most k+1 evenly spread samples of n items (k >= 1):
// keeps both ends of a polyline.
std::vector<int> SpreadIndices(int n, int k) {
  std::vector<int> idx;
  if (n <= 0) return idx;
  if (k >= n - 1) {
    idx.resize(n);
    for (int i = 0; i < n; ++i) idx[i] = i;
    return idx;
  }
  idx.reserve(k + 1);
  for (int i = 0; i <= k; ++i) {
    idx.push_back(static_cast<int>(std::llround(static_cast<double>(i) * (n - 1) / k)));
  }
  return idx;
}

// MuJoCo filters 2-D textures trilinearly (GL_LINEAR_MIPMAP_LINEAR); in a software rasteriser
// that is about 40 % of a frame over a textured floor. The nearest texel of the nearest mip level
// looks the same on checker and flat textures at video resolution.
void CheapTextureFiltering(const RenderContext& context, const mjrContext& gl) {
  constexpr unsigned kTexture2d = 0x0DE1;        // GL_TEXTURE_2D
  constexpr unsigned kMinFilter = 0x2801;        // GL_TEXTURE_MIN_FILTER
  constexpr int kNearestMipmapNearest = 0x2700;  // GL_NEAREST_MIPMAP_NEAREST
  using BindTexture = void (*)(unsigned, unsigned);
  using TexParameteri = void (*)(unsigned, unsigned, int);
  auto bind = reinterpret_cast<BindTexture>(context.GetProcAddress("glBindTexture"));
  auto param = reinterpret_cast<TexParameteri>(context.GetProcAddress("glTexParameteri"));
  if (bind == nullptr || param == nullptr) return;  // keep MuJoCo's filtering
  for (int t = 0; t < gl.ntexture; ++t) {
    if (gl.textureType[t] != mjTEXTURE_2D) continue;
    bind(kTexture2d, gl.texture[t]);
    param(kTexture2d, kMinFilter, kNearestMipmapNearest);
  }
  bind(kTexture2d, 0);
}

// An mjvScene from mjv_defaultScene, its buffers (mjv_makeScene) freed with mjv_freeScene.
struct SceneOwner {
  SceneOwner() { mjv_defaultScene(&scene); }
  ~SceneOwner() { mjv_freeScene(&scene); }
  SceneOwner(const SceneOwner&) = delete;
  SceneOwner& operator=(const SceneOwner&) = delete;
  mjvScene scene;
};

// An mjrContext from mjr_defaultContext, freed with mjr_freeContext once Make() made it. The GL
// context it was made in must be current when it goes (Renderer keeps it so).
struct GlOwner {
  GlOwner() { mjr_defaultContext(&gl); }
  ~GlOwner() {
    if (made) mjr_freeContext(&gl);
  }
  GlOwner(const GlOwner&) = delete;
  GlOwner& operator=(const GlOwner&) = delete;
  void Make(const mjModel* m, int font) {
    mjr_makeContext(m, &gl, font);
    made = true;
  }
  mjrContext gl;
  bool made = false;
};

// Render-only quality for a software rasteriser ("fast").
void CoarsenForSoftware(mjModel* m) {
  m->vis.quality.offsamples = 0;
  // Built-in meshes: a software rasteriser pays per vertex (fixed-function lighting), and the
  // defaults (28 slices x 16 stacks, boxes as 4x4 quads per face) make a few thousand overlay
  // geoms cost ten times the world. Coarser meshes look the same at video resolution.
  m->vis.quality.numslices = std::min(m->vis.quality.numslices, 12);
  m->vis.quality.numstacks = std::min(m->vis.quality.numstacks, 6);
  m->vis.quality.numquads = 1;
  // MuJoCo draws a plane as a grid with the spacing of its third size: a 0.1 m grid over a
  // 60 m x 20 m floor is 120 000 quads, most of the frame time in a software rasteriser.
  // About 8 cells along the longer side look the same under directional/head lights.
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_type[g] != mjGEOM_PLANE) continue;
    mjtNum* size = m->geom_size + 3 * g;
    const double extent = std::max({size[0], size[1], mjtNum(5.0)});
    size[2] = std::max(size[2], mjtNum(extent / 8.0));
  }
}

// How many overlay geoms each layer asks for, and the common share of them the budget allows.
struct OverlayPlan {
  int n_planned = 0, n_flown = 0, n_lidar = 0, n_cells = 0, n_funnel = 0, n_tunnel = 0;
  int n_goal = 0, n_fov = 0;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> cell_boxes;
  std::vector<int> funnel_kept, tunnel_kept;  // tube centres kept (SpacedIndices)
  long requested = 0;
  double share = 1.0;
  int Allowed(int n) const { return static_cast<int>(std::floor(n * share)); }
};

OverlayPlan PlanOverlay(const RenderOverlay& o, const RenderConfig& c, int budget) {
  const auto segments = [](std::size_t n) { return n > 1 ? static_cast<int>(n) - 1 : 0; };
  OverlayPlan p;
  p.n_planned = c.show_planned_path ? segments(o.planned_path.size()) : 0;
  p.n_flown = c.show_flown_path ? segments(o.flown_path.size()) : 0;
  p.n_lidar = c.show_lidar_hits ? static_cast<int>(o.lidar_hits.size()) : 0;
  p.n_fov = c.show_fov ? segments(o.fov_fan.size()) : 0;
  if (c.show_map && o.cell_size > 0.0) {
    p.cell_boxes = CellRuns(o.occupied_cells, o.cell_size, 0.1 * o.cell_size);
  }
  p.n_cells = static_cast<int>(p.cell_boxes.size());
  // Tubes: centres at least one diameter apart (SpacedIndices).
  const bool funnel_ok = o.funnel_radii.size() == o.funnel_centres.size();
  if (c.show_funnel && funnel_ok && !o.funnel_centres.empty()) {
    double r_min = 0.0;
    for (double rad : o.funnel_radii)
      r_min = rad > 0.0 && (r_min == 0.0 || rad < r_min) ? rad : r_min;
    p.funnel_kept = SpacedIndices(o.funnel_centres, 2.0 * r_min);
  }
  if (c.show_tunnel && o.tunnel_radius > 0.0) {
    p.tunnel_kept = SpacedIndices(o.tunnel_centres, 2.0 * o.tunnel_radius);
  }
  p.n_funnel = segments(p.funnel_kept.size());
  p.n_tunnel = segments(p.tunnel_kept.size());
  p.n_goal = o.goal ? 1 : 0;
  p.requested = static_cast<long>(p.n_planned) + p.n_flown + p.n_lidar + p.n_cells + p.n_funnel +
                p.n_tunnel + p.n_goal + p.n_fov;
  p.share = p.requested > budget ? static_cast<double>(budget) / p.requested : 1.0;
  return p;
}

}  // namespace

// Every MuJoCo object here has an owner member, freed in reverse order (GL resources, scene,
// data, model) however the Renderer ends, a throw from its constructor included. mjvCamera and
// mjvOption hold no resources.
struct Renderer::Impl {
  Impl() {
    mjv_defaultCamera(&camera);
    mjv_defaultOption(&option);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  ModelPtr model;  // render-only copy of the simulator's model
  DataPtr data;    // copy of the simulator's state, refreshed every frame
  SceneOwner scene_owner;
  GlOwner gl_owner;
  mjvScene& scene = scene_owner.scene;
  mjrContext& gl = gl_owner.gl;
  mjvCamera camera;
  mjvOption option;
  mjvGLCamera drawn_camera{};  // the camera of the last Draw()
  mjrRect viewport{0, 0, 0, 0};
  std::vector<std::uint8_t> readback;            // bottom row first, as OpenGL returns it
  void (*pixel_store)(unsigned, int) = nullptr;  // glPixelStorei
  bool drawn = false;

  // Adds one overlay geom; nullptr when the scene is full.
  mjvGeom* NewGeom(int type, const mjtNum size[3], const mjtNum pos[3], const mjtNum mat[9],
                   const Rgba& c) {
    if (scene.ngeom >= scene.maxgeom) return nullptr;
    mjvGeom* g = scene.geoms + scene.ngeom;
    const float rgba[4] = {c.r, c.g, c.b, c.a};
    mjv_initGeom(g, type, size, pos, mat, rgba);
    g->category = mjCAT_DECOR;
    g->objtype = mjOBJ_UNKNOWN;
    g->objid = -1;
    g->segid = scene.ngeom;
    scene.ngeom++;
    return g;
  }

  // A connector (capsule or cylinder) between a and b of radius `width`; false if full or
  // degenerate.
  bool Connector(int type, double width, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 const Rgba& c) {
    if ((b - a).squaredNorm() < 1e-18) return true;  // nothing to draw
    mjvGeom* g = NewGeom(mjGEOM_NONE, nullptr, nullptr, nullptr, c);
    if (g == nullptr) return false;
    mjv_makeConnector(g, type, width, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
    return true;
  }

  // A thin square bar from a to b, half-width `width`: 12 triangles, against ~150 for a
  // cylinder connector, for the many segments of path polylines.
  bool Bar(double width, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Rgba& c) {
    const Eigen::Vector3d d = b - a;
    const double length = d.norm();
    if (length < 1e-9) return true;  // nothing to draw, not a capacity problem
    const mjtNum dir[3] = {d.x(), d.y(), d.z()};
    mjtNum quat[4], mat[9];
    mju_quatZ2Vec(quat, dir);
    mju_quat2Mat(mat, quat);
    const Eigen::Vector3d mid = 0.5 * (a + b);
    const mjtNum size[3] = {width, width, 0.5 * length};
    const mjtNum pos[3] = {mid.x(), mid.y(), mid.z()};
    mjvGeom* g = NewGeom(mjGEOM_BOX, size, pos, mat, c);
    if (g != nullptr) g->emission = 0.3f;
    return g != nullptr;
  }

  bool Box(const Eigen::Vector3d& p, const Eigen::Vector3d& half, const Rgba& c) {
    const mjtNum size[3] = {half.x(), half.y(), half.z()};
    const mjtNum pos[3] = {p.x(), p.y(), p.z()};
    mjvGeom* g = NewGeom(mjGEOM_BOX, size, pos, nullptr, c);
    if (g != nullptr) g->emission = 0.2f;
    return g != nullptr;
  }

  // Polylines: thin bars between at most k + 1 kept vertices (both ends always kept).
  void Polyline(const std::vector<Eigen::Vector3d>& pts, int k, double width, const Rgba& colour) {
    if (k < 1) return;
    const std::vector<int> idx = SpreadIndices(static_cast<int>(pts.size()), k);
    for (std::size_t i = 1; i < idx.size(); ++i) {
      if (!Bar(width, pts[idx[i - 1]], pts[idx[i]], colour)) return;
    }
  }

  // Point sets: k of the first n points, every (n / k)-th.
  void Points(const std::vector<Eigen::Vector3d>& pts, int n, int k, const Eigen::Vector3d& half,
              const Rgba& colour) {
    if (k < 1) return;
    const double stride = static_cast<double>(n) / k;
    for (int i = 0; i < k; ++i) {
      const auto j = static_cast<std::size_t>(i * stride);
      if (!Box(pts[j], half, colour)) return;
    }
  }

  // k of the map's cell boxes, evenly strided.
  void CellBoxes(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& boxes, int k) {
    const int n = static_cast<int>(boxes.size());
    const double stride = k > 0 ? static_cast<double>(n) / k : 0.0;
    for (int i = 0; i < k; ++i) {
      const auto& box = boxes[static_cast<std::size_t>(i * stride)];
      if (!Box(box.first, box.second, kCellColour)) break;
    }
  }

  // A tube through the kept centres (indices into centres), at most k capsules; radius per
  // centre from `radii` if given, else `radius`.
  void Tube(const std::vector<Eigen::Vector3d>& centres, const std::vector<int>& kept, int k,
            const std::vector<double>* radii, double radius, const Rgba& colour) {
    if (k < 1) return;
    const std::vector<int> pick = SpreadIndices(static_cast<int>(kept.size()), k);
    for (std::size_t i = 1; i < pick.size(); ++i) {
      const int a = kept[pick[i - 1]], b = kept[pick[i]];
      const double rad = radii != nullptr ? 0.5 * ((*radii)[a] + (*radii)[b]) : radius;
      if (rad <= 0.0) continue;
      if (!Connector(mjGEOM_CAPSULE, rad, centres[a], centres[b], colour)) return;
    }
  }

  // The render copy: same sizes as the simulator's model (mj_copyData needs that), with the
  // off-screen buffer sized for this renderer.
  void CopyModel(const mjModel* sim_model, const RenderConfig& config) {
    model.reset(mj_copyModel(nullptr, sim_model));
    if (model == nullptr) throw std::runtime_error("Renderer: mj_copyModel failed");
    data.reset(mj_makeData(model.get()));
    if (data == nullptr) throw std::runtime_error("Renderer: mj_makeData failed");
    model->vis.global.offwidth = config.width;
    model->vis.global.offheight = config.height;
  }

  // Room for the model's geoms, the overlay budget and MuJoCo's extras; no site clutter.
  void MakeScene(const RenderConfig& config, bool fast) {
    for (int i = 0; i < mjNGROUP; ++i) option.sitegroup[i] = 0;  // rotor/imu/lidar sites
    mjv_makeScene(model.get(), &scene, model->ngeom + config.max_overlay_geoms + kSceneMargin);
    if (fast) {
      scene.flags[mjRND_SHADOW] = 0;
      scene.flags[mjRND_REFLECTION] = 0;
      scene.flags[mjRND_SKYBOX] = 0;
    }
  }

  // The GL context with a font for the frame height; throws UserError if the backend's
  // off-screen buffer is smaller than the frame.
  void MakeGl(const RenderConfig& config, const RenderContext& context) {
    const int font = config.height >= 1000  ? mjFONTSCALE_200
                     : config.height >= 700 ? mjFONTSCALE_150
                                            : mjFONTSCALE_100;
    gl_owner.Make(model.get(), font);
    mjr_setBuffer(mjFB_OFFSCREEN, &gl);
    if (gl.currentBuffer != mjFB_OFFSCREEN || gl.offWidth < config.width ||
        gl.offHeight < config.height) {
      const std::string got = std::to_string(gl.offWidth) + "x" + std::to_string(gl.offHeight);
      throw UserError("render backend " + config::ToString(context.backend()) +
                      ": off-screen buffer " + got + ": needed " + std::to_string(config.width) +
                      "x" + std::to_string(config.height));
    }
  }

  void FindPixelStore(const RenderConfig& config, const RenderContext& context) {
    pixel_store =
        reinterpret_cast<void (*)(unsigned, int)>(context.GetProcAddress("glPixelStorei"));
    if (pixel_store == nullptr && (3 * config.width) % 4 != 0) {
      throw UserError("render backend " + config::ToString(context.backend()) +
                      ": no glPixelStorei: width " + std::to_string(config.width) +
                      ": allowed a multiple of 4");
    }
  }
};

Renderer::Renderer(const Simulator& sim, const RenderConfig& config)
    : sim_(sim), config_(config), impl_(std::make_unique<Impl>()) {
  config_.Validate();
  context_ = CreateRenderContext(config_.backend);
  Impl& r = *impl_;
  const bool fast = config_.quality == RenderQuality::kFast;
  // A private model copy: the render-only settings must not reach the simulator's.
  r.CopyModel(sim.model(), config_);
  if (fast) CoarsenForSoftware(r.model.get());
  r.MakeScene(config_, fast);
  r.MakeGl(config_, *context_);
  if (fast) CheapTextureFiltering(*context_, r.gl);
  // Read-back of rows whose bytes are not a multiple of 4 needs glPixelStorei.
  r.FindPixelStore(config_, *context_);
  r.viewport = {0, 0, config_.width, config_.height};
  if (config_.camera == CameraKind::kChase) {
    chase_ = std::make_unique<ChaseCamera>(sim, config_.chase_distance, config_.chase_height);
  }
  r.readback.resize(static_cast<std::size_t>(config_.width) * config_.height * 3);
}

Renderer::~Renderer() {
  context_->MakeCurrent();
  impl_.reset();  // before the context goes
}

int Renderer::scene_capacity() const { return impl_->scene.maxgeom; }

void Renderer::UpdateCamera() {
  Impl& r = *impl_;
  const mjData* d = r.data.get();
  mjvCamera& cam = r.camera;
  cam.type = mjCAMERA_FREE;
  cam.fixedcamid = -1;
  cam.trackbodyid = -1;
  switch (config_.camera) {
    case CameraKind::kChase: {
      const int b = sim_.vehicle_body();
      ChasePose pose;
      pose.time_s = d->time;
      pose.p_W = Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
      pose.R_WB = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * b);
      const controller::VehicleState state = sim_.TrueState();
      pose.v_W = state.v_W;
      pose.yaw_rate = (state.q_WB * state.w_B).z();
      const ChasePlacement c = chase_->Update(pose);
      for (int i = 0; i < 3; ++i) cam.lookat[i] = c.lookat_W[i];
      cam.distance = c.distance_m;
      cam.azimuth = c.azimuth_rad * kRadToDeg;
      cam.elevation = c.elevation_rad * kRadToDeg;
      break;
    }
    case CameraKind::kTop: {
      Eigen::Vector3d lo = config_.top_view_min, hi = config_.top_view_max;
      if (lo == hi) {
        lo = sim_.world().bounds_min;
        hi = sim_.world().bounds_max;
      }
      const double aspect = static_cast<double>(config_.width) / config_.height;
      const double half_y = 0.5 * (hi.y() - lo.y());
      const double half_x = 0.5 * (hi.x() - lo.x());
      const double half_h = 1.05 * std::max(half_y, half_x / aspect);
      const double fovy = r.model->vis.global.fovy / kRadToDeg;
      cam.lookat[0] = 0.5 * (lo.x() + hi.x());
      cam.lookat[1] = 0.5 * (lo.y() + hi.y());
      cam.lookat[2] = 0.0;
      cam.distance = half_h / std::tan(0.5 * fovy);
      // Looking straight down with image up = world +y: MuJoCo's free camera has
      // up = (cos az, sin az, 0) at elevation -90.
      cam.azimuth = 90.0;
      cam.elevation = -90.0;
      break;
    }
    case CameraKind::kFixed: {
      const Eigen::Vector3d dir = config_.fixed_lookat - config_.fixed_pos;
      const double dist = dir.norm();
      for (int i = 0; i < 3; ++i) cam.lookat[i] = config_.fixed_lookat[i];
      cam.distance = dist;
      cam.azimuth = std::atan2(dir.y(), dir.x()) * kRadToDeg;
      cam.elevation = std::asin(std::clamp(dir.z() / dist, -1.0, 1.0)) * kRadToDeg;
      break;
    }
  }
}

void Renderer::AddOverlay(const RenderOverlay& o) {
  Impl& r = *impl_;
  const int start = r.scene.ngeom;
  // Requested geoms per layer; all layers shrink by the same factor beyond the budget.
  const OverlayPlan plan =
      PlanOverlay(o, config_, std::min(config_.max_overlay_geoms, r.scene.maxgeom - r.scene.ngeom));
  // Opaque layers first.
  if (plan.n_cells > 0) r.CellBoxes(plan.cell_boxes, plan.Allowed(plan.n_cells));
  if (plan.n_lidar > 0) {
    r.Points(o.lidar_hits, plan.n_lidar, plan.Allowed(plan.n_lidar),
             Eigen::Vector3d::Constant(0.025), kLidarColour);
  }
  if (plan.n_planned > 0) {
    r.Polyline(o.planned_path, plan.Allowed(plan.n_planned), 0.025, kPlannedColour);
  }
  if (plan.n_flown > 0) r.Polyline(o.flown_path, plan.Allowed(plan.n_flown), 0.02, kFlownColour);
  if (plan.n_fov > 0) r.Polyline(o.fov_fan, plan.Allowed(plan.n_fov), 0.012, kFovColour);
  if (plan.n_goal > 0) {
    const mjtNum size[3] = {0.2, 0.2, 0.2};
    const mjtNum pos[3] = {o.goal->x(), o.goal->y(), o.goal->z()};
    r.NewGeom(mjGEOM_SPHERE, size, pos, nullptr, kGoalColour);
  }
  // Translucent tubes last: MuJoCo blends transparent geoms over what is already drawn.
  if (plan.n_funnel > 0) {
    r.Tube(o.funnel_centres, plan.funnel_kept, plan.Allowed(plan.n_funnel), &o.funnel_radii, 0.0,
           kFunnelColour);
  }
  if (plan.n_tunnel > 0) {
    r.Tube(o.tunnel_centres, plan.tunnel_kept, plan.Allowed(plan.n_tunnel), nullptr,
           o.tunnel_radius, kTunnelColour);
  }
  overlay_geoms_ = r.scene.ngeom - start;
  overlay_dropped_ = static_cast<int>(std::max<long>(0, plan.requested - overlay_geoms_));
}

std::string Renderer::StatusText(const RenderOverlay& overlay, std::string* values) const {
  char buf[256];
  const double speed = sim_.TrueState().v_W.norm();
  const double wind = sim_.AirVelocity().norm();
  std::snprintf(buf, sizeof(buf), "%.2f s\n%.2f m/s\n%.2f m/s", impl_->data->time, speed, wind);
  *values = buf;
  std::string labels = "time\nspeed\nwind";
  if (!overlay.planner_status.empty()) {
    labels += "\nplanner";
    *values += "\n" + overlay.planner_status;
  }
  return labels;
}

void Renderer::Draw(const RenderOverlay& overlay) {
  Impl& r = *impl_;
  context_->MakeCurrent();

  auto t0 = Clock::now();
  // The simulator's state into the renderer's own mjData: mjv_updateScene never sees the
  // simulator's mjData, so rendering cannot change the simulation.
  mj_copyData(r.data.get(), r.model.get(), sim_.data());
  timing_.copy_state_ms = MsSince(t0);

  t0 = Clock::now();
  UpdateCamera();
  mjv_updateScene(r.model.get(), r.data.get(), &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  if (config_.quality == RenderQuality::kFast && r.scene.nlight > 1) {
    r.scene.nlight = 1;  // the headlight (MuJoCo adds it first) or the model's first light
  }
  AddOverlay(overlay);
  timing_.update_scene_ms = MsSince(t0);

  t0 = Clock::now();
  mjr_render(r.viewport, &r.scene, &r.gl);
  if (config_.show_text) {
    std::string values;
    const std::string labels = StatusText(overlay, &values);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, r.viewport, labels.c_str(), values.c_str(), &r.gl);
    if (!overlay.text.empty()) {
      mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, r.viewport, overlay.text.c_str(), nullptr,
                  &r.gl);
    }
  }
  mjr_finish();
  timing_.render_ms = MsSince(t0);
  r.drawn_camera = mjv_averageCamera(r.scene.camera, r.scene.camera + 1);
  r.drawn = true;
}

void Renderer::ReadFrame(Frame* frame) {
  Impl& r = *impl_;
  if (!r.drawn) throw std::logic_error("Renderer::ReadFrame before Draw");
  context_->MakeCurrent();
  const auto t0 = Clock::now();
  // Rows of width * 3 bytes, unpadded: OpenGL pads rows to 4 bytes by default, which would
  // overrun the buffer for widths that are not a multiple of 4.
  if (r.pixel_store != nullptr) r.pixel_store(0x0D05 /* GL_PACK_ALIGNMENT */, 1);
  mjr_readPixels(r.readback.data(), nullptr, r.viewport, &r.gl);
  const int w = config_.width, h = config_.height;
  const std::size_t row = static_cast<std::size_t>(w) * 3;
  frame->width = w;
  frame->height = h;
  frame->rgb.resize(row * h);
  frame->time = r.data->time;
  for (int y = 0; y < h; ++y) {
    std::memcpy(frame->rgb.data() + y * row, r.readback.data() + (h - 1 - y) * row, row);
  }
  timing_.readback_ms = MsSince(t0);
}

void Renderer::Render(const RenderOverlay& overlay, Frame* frame) {
  Draw(overlay);
  ReadFrame(frame);
}

Eigen::Vector3d Renderer::CameraPosition() const {
  const mjvGLCamera& c = impl_->drawn_camera;
  return Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]);
}

std::optional<Eigen::Vector2d> Renderer::Project(const Eigen::Vector3d& p_W) const {
  const mjvGLCamera& c = impl_->drawn_camera;
  const Eigen::Vector3d pos(c.pos[0], c.pos[1], c.pos[2]);
  const Eigen::Vector3d forward(c.forward[0], c.forward[1], c.forward[2]);
  const Eigen::Vector3d up(c.up[0], c.up[1], c.up[2]);
  const Eigen::Vector3d right = forward.cross(up);
  const Eigen::Vector3d v = p_W - pos;
  const double depth = v.dot(forward);
  if (depth <= 0.0) return std::nullopt;
  // mjr_render's frustum: vertical [bottom, top] at the near plane, horizontal centred on
  // frustum_center with the viewport's aspect ratio.
  const double x_near = v.dot(right) * c.frustum_near / depth;
  const double y_near = v.dot(up) * c.frustum_near / depth;
  const double w = config_.width, h = config_.height;
  const double half_width = 0.5 * (w / h) * (c.frustum_top - c.frustum_bottom);
  const double left = c.frustum_center - half_width;
  const double col = (x_near - left) / (2.0 * half_width) * w;
  const double row_up = (y_near - c.frustum_bottom) / (c.frustum_top - c.frustum_bottom) * h;
  return Eigen::Vector2d(col, h - row_up);
}

}  // namespace quadloop::sim
