// Renderer, render contexts and frame sinks: a rendered frame shows the vehicle where the camera
// projection says, rendering leaves the simulation untouched, overlays are capped, the MP4
// decodes with the right frame count and size, and bad back-end names give clear errors.
#include "sim/render/renderer.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/core/simulator.h"
#include "sim/render/render_context.h"
#include "sim/render/video_writer.h"
#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"
#include "test/sim/test_util.h"

namespace quadloop::sim {
namespace {

namespace fs = std::filesystem;

// Runs a shell command, returns its stdout (trailing newline removed).
std::string Capture(const std::string& command) {
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) return out;
  char buf[256];
  while (std::fgets(buf, sizeof(buf), p) != nullptr) out += buf;
  ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// The top face of the lidar case (rgba 0.9 0.5 0.1) facing the headlight: bright red, green about
// half of red, blue low. Its side faces are darker (grazing light) and left out, so that the
// centroid is the centre of a square parallel to the image plane, which projects exactly.
// Propeller 0 (0.9 0.2 0.1, seen through the translucent hull) has less green and more blue
// (about 0.4 R and 0.34 R), the floor is grey.
bool IsLitOrange(const std::uint8_t* px) {
  const int r = px[0], g = px[1], b = px[2];
  return r > 180 && g > 0.48 * r && g < 0.7 * r && b < 0.25 * r;
}

struct Centroid {
  int count = 0;
  Eigen::Vector2d mean{Eigen::Vector2d::Zero()};  // (column, row) of pixel centres
};

Centroid OrangeCentroid(const Frame& f) {
  Centroid c;
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      if (!IsLitOrange(f.Pixel(x, y))) continue;
      ++c.count;
      c.mean += Eigen::Vector2d(x + 0.5, y + 0.5);
    }
  }
  if (c.count > 0) c.mean /= c.count;
  return c;
}

ScenarioConfig EmptyWorld() { return test::ScenarioWithWorld("worlds/empty.xml"); }

RenderConfig TopConfig(int width, int height) {
  RenderConfig c;
  c.width = width;
  c.height = height;
  c.camera = CameraKind::kTop;
  c.top_view_min = Eigen::Vector3d(-2.0, -1.5, 0.0);
  c.top_view_max = Eigen::Vector3d(2.0, 1.5, 0.0);
  c.show_text = false;
  return c;
}

// Centre of the top face of the lidar case (the part a top-down camera sees), world, m.
Eigen::Vector3d LidarCaseTop(const Simulator& sim) {
  const mjModel* m = sim.model();
  const int g = mj_name2id(m, mjOBJ_GEOM, "lidar_case");
  EXPECT_GE(g, 0);
  const mjtNum* p = sim.data()->geom_xpos + 3 * g;
  return Eigen::Vector3d(p[0], p[1], p[2] + m->geom_size[3 * g + 2]);
}

TEST(RendererTest, TopViewShowsTheVehicleWhereTheProjectionSays) {
  Simulator sim(EmptyWorld());
  Renderer renderer(sim, TopConfig(640, 480));
  Frame frame;
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.7, -0.4, 1.5), Eigen::Vector3d(-1.0, 0.6, 1.2)}) {
    sim.Reset(p);
    renderer.Render(RenderOverlay{}, &frame);
    ASSERT_EQ(frame.width, 640);
    ASSERT_EQ(frame.height, 480);
    ASSERT_EQ(frame.rgb.size(), 640u * 480u * 3u);

    // Not blank: the checker floor and the vehicle give varied pixels.
    double sum = 0.0, sum2 = 0.0;
    for (std::uint8_t v : frame.rgb) {
      sum += v;
      sum2 += static_cast<double>(v) * v;
    }
    const double n = static_cast<double>(frame.rgb.size());
    const double stddev = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    EXPECT_GT(sum / n, 20.0);
    EXPECT_GT(stddev, 5.0);

    const Centroid c = OrangeCentroid(frame);
    const std::optional<Eigen::Vector2d> expected = renderer.Project(LidarCaseTop(sim));
    ASSERT_TRUE(expected.has_value());
    // The 6 cm face is about 10 px across from 3.5 m at this zoom.
    EXPECT_GT(c.count, 30) << "at " << p.transpose();
    EXPECT_LT(c.count, 400) << "at " << p.transpose();
    EXPECT_NEAR(c.mean.x(), expected->x(), 1.0) << "at " << p.transpose();
    EXPECT_NEAR(c.mean.y(), expected->y(), 1.0) << "at " << p.transpose();
  }
}

TEST(RendererTest, ProjectionPutsTheViewCentreInTheImageCentre) {
  Simulator sim(EmptyWorld());
  Renderer renderer(sim, TopConfig(320, 240));
  Frame frame;
  renderer.Render(RenderOverlay{}, &frame);
  // Top view box centre on the ground: image centre; +x to the right, +y up.
  const Eigen::Vector2d centre = *renderer.Project(Eigen::Vector3d(0, 0, 0));
  EXPECT_NEAR(centre.x(), 160.0, 1e-3);
  EXPECT_NEAR(centre.y(), 120.0, 1e-3);
  const Eigen::Vector2d right = *renderer.Project(Eigen::Vector3d(1, 0, 0));
  const Eigen::Vector2d up = *renderer.Project(Eigen::Vector3d(0, 1, 0));
  EXPECT_GT(right.x(), centre.x() + 10);
  EXPECT_NEAR(right.y(), centre.y(), 1e-3);
  EXPECT_LT(up.y(), centre.y() - 10);
  EXPECT_NEAR(up.x(), centre.x(), 1e-3);
}

TEST(RendererTest, RenderingDoesNotChangeTheSimulation) {
  const ScenarioConfig config = EmptyWorld();
  Simulator rendered(config), plain(config);
  RenderConfig rc;
  rc.width = 162;  // rows of 486 bytes: not a multiple of 4
  rc.height = 120;
  Renderer renderer(rendered, rc);
  Frame frame;
  RenderOverlay overlay;
  overlay.flown_path = {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 1)};
  const Eigen::Vector4d thrust = Eigen::Vector4d::Constant(3.3);
  for (int k = 0; k < 200; ++k) {
    rendered.SetRotorThrustCommand(thrust);
    plain.SetRotorThrustCommand(thrust);
    rendered.Step();
    plain.Step();
    if (k % 20 == 0) renderer.Render(overlay, &frame);
  }
  const mjModel* m = rendered.model();
  const mjData* a = rendered.data();
  const mjData* b = plain.data();
  EXPECT_EQ(a->time, b->time);
  for (int i = 0; i < m->nq; ++i) EXPECT_EQ(a->qpos[i], b->qpos[i]) << "qpos " << i;
  for (int i = 0; i < m->nv; ++i) EXPECT_EQ(a->qvel[i], b->qvel[i]) << "qvel " << i;
  for (int i = 0; i < m->nu; ++i) EXPECT_EQ(a->ctrl[i], b->ctrl[i]) << "ctrl " << i;
}

TEST(RendererTest, OverlaysAreDecimatedToTheBudget) {
  Simulator sim(EmptyWorld());
  RenderConfig rc;
  rc.width = 160;
  rc.height = 120;
  rc.max_overlay_geoms = 500;
  Renderer renderer(sim, rc);
  RenderOverlay o;
  for (int i = 0; i < 20000; ++i) {
    const double u = i / 20000.0;
    o.lidar_hits.emplace_back(10 * u, 3.0, 1.5);
    o.occupied_cells.emplace_back(10 * u, -3.0, 0.0);
    o.planned_path.emplace_back(10 * u, std::sin(u), 1.5);
  }
  o.funnel_centres = {Eigen::Vector3d(0, 0, 1.5), Eigen::Vector3d(1, 0, 1.5)};
  o.funnel_radii = {0.2, 0.3};
  Frame frame;
  renderer.Render(o, &frame);
  EXPECT_LE(renderer.overlay_geoms(), 500);
  EXPECT_GT(renderer.overlay_geoms(), 400);
  // 20000 hits + 19999 path segments + 1 merged run of cells + 1 funnel capsule requested.
  EXPECT_EQ(renderer.overlay_geoms() + renderer.overlay_geoms_dropped(), 40001);
  EXPECT_LE(renderer.scene_capacity(), sim.model()->ngeom + 500 + 1000);
}

TEST(RendererTest, VideoDecodesWithTheRightFrameCountAndSize) {
  if (FindOnPath("ffprobe").empty()) GTEST_SKIP() << "ffprobe is not installed";
  const fs::path dir = test::TempDir("renderer_video");
  const std::string path = (dir / "out.mp4").string();
  Simulator sim(EmptyWorld());
  RenderConfig rc = TopConfig(320, 240);
  rc.show_text = true;
  Renderer renderer(sim, rc);
  VideoOptions vo;
  vo.width = 320;
  vo.height = 240;
  vo.fps = 25;
  vo.preset = "ultrafast";
  Mp4Writer writer(path, vo);
  Frame frame;
  for (int k = 0; k < 37; ++k) {
    sim.Reset(Eigen::Vector3d(-1.5 + 0.08 * k, 0.0, 1.5));
    renderer.Render(RenderOverlay{}, &frame);
    writer.Write(frame);
  }
  writer.Close();
  EXPECT_EQ(writer.frames_written(), 37);
  EXPECT_FALSE(fs::exists(path + ".ffmpeg.log"));
  const std::string probe = Capture(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" +
      path + "'");
  EXPECT_EQ(probe, "h264,320,240,37");
  fs::remove_all(dir);
}

TEST(RendererTest, PngFramesAreWrittenAndDecode) {
  const fs::path dir = test::TempDir("renderer_png");
  Frame frame;
  frame.width = 6;
  frame.height = 4;
  frame.rgb.assign(6 * 4 * 3, 0);
  for (std::size_t i = 0; i < frame.rgb.size(); ++i)
    frame.rgb[i] = static_cast<std::uint8_t>(i * 7);
  {
    PngFrameWriter writer((dir / "frames").string());
    for (int k = 0; k < 3; ++k) writer.Write(frame);
    writer.Close();
    EXPECT_EQ(writer.frames_written(), 3);
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(fs::exists(dir / "frames" / ("frame_00000" + std::to_string(k) + ".png")));
  }
  if (!FindOnPath("ffmpeg").empty()) {
    // Decode the PNG back to raw RGB: bit-exact.
    const std::string raw = (dir / "back.rgb").string();
    Capture("ffmpeg -v error -y -i '" + (dir / "frames" / "frame_000001.png").string() +
            "' -f rawvideo -pix_fmt rgb24 '" + raw + "'");
    std::ifstream in(raw, std::ios::binary);
    std::vector<std::uint8_t> back((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
    EXPECT_EQ(back, frame.rgb);
  }
  fs::remove_all(dir);
}

TEST(RendererTest, MissingFfmpegGivesAClearError) {
  const fs::path dir = test::TempDir("renderer_noffmpeg");
  const char* old = std::getenv("PATH");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("PATH", dir.string().c_str(), 1);
  VideoOptions vo;
  vo.width = 64;
  vo.height = 48;
  try {
    Mp4Writer writer((dir / "x.mp4").string(), vo);
    ADD_FAILURE() << "no error without ffmpeg";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg program is not on PATH"), std::string::npos)
        << e.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
  fs::remove_all(dir);
}

TEST(RenderContextTest, UnknownBackendNameGivesAClearError) {
  // A name becomes a RenderBackend once, where it is read: the scenario's render.backend ...
  try {
    LoadScenario(DefaultConfigPath(), {"render.backend=vulkan"});
    ADD_FAILURE() << "no error for backend vulkan";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("render.backend: vulkan: allowed auto | osmesa | egl"),
              std::string::npos)
        << e.what();
  }
  // ... and bench render's --backend (BenchRenderCommandTest below).
  try {
    config::ParseChoice<RenderBackend>("render backend", "vulkan");
    ADD_FAILURE() << "no error for backend vulkan";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "render backend: vulkan: allowed auto | osmesa | egl");
  }
  RenderConfig rc;
  rc.backend = static_cast<RenderBackend>(9);
  try {
    rc.Validate();
    ADD_FAILURE() << "no error for backend 9";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "backend: 9: allowed auto | osmesa | egl");
  }
}

TEST(RenderContextTest, SecondBackendInOneProcessGivesAClearError) {
  const std::unique_ptr<RenderContext> first = CreateRenderContext(RenderBackend::kAuto);
  EXPECT_FALSE(first->gl_renderer().empty());
  EXPECT_NE(first->backend(), RenderBackend::kAuto);
  const RenderBackend other =
      first->backend() == RenderBackend::kEgl ? RenderBackend::kOsmesa : RenderBackend::kEgl;
  try {
    CreateRenderContext(other);
    ADD_FAILURE() << "no error for a second back end";
  } catch (const UserError& e) {
    EXPECT_NE(
        std::string(e.what()).find("already renders with " + config::ToString(first->backend())),
        std::string::npos)
        << e.what();
  }
  // The same back end again is fine.
  EXPECT_EQ(CreateRenderContext(first->backend())->backend(), first->backend());
}

// Each back end in its own process (MuJoCo binds OpenGL once per process), through the CLI.
TEST(BenchRenderCommandTest, PrintsOneJsonObjectWithEitherBackend) {
  for (const std::string backend : {"osmesa", "egl"}) {
    const test::CommandResult r = test::RunQuadloop("bench render --frames 3 --backend " + backend);
    ASSERT_EQ(r.status, 0) << r.output;
    const std::size_t brace = r.output.find('{');
    ASSERT_NE(brace, std::string::npos) << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output.substr(brace));
    EXPECT_EQ(j["backend"], backend);
    ASSERT_EQ(j["results"].size(), 2u);
    EXPECT_EQ(j["results"][0]["width"], 640);
    EXPECT_EQ(j["results"][1]["height"], 720);
    for (const auto& res : j["results"]) {
      EXPECT_GT(res["fps"].get<double>(), 0.0);
      EXPECT_GT(res["fps_render_only"].get<double>(), 0.0);
      EXPECT_GT(res["fps_readback_only"].get<double>(), 0.0);
      EXPECT_GT(res["video_bytes"].get<long long>(), 0);
    }
  }
}

TEST(BenchRenderCommandTest, UnknownBackendExitsWithStatus2AndSaysWhatIsAllowed) {
  const test::CommandResult r = test::RunQuadloop("bench render --frames 1 --backend vulkan");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("backend: vulkan: allowed auto | osmesa | egl"), std::string::npos)
      << r.output;
}

TEST(RenderConfigTest, ValidateNamesKeyValueAndRange) {
  RenderConfig rc;
  rc.Validate();
  rc.width = 641;
  try {
    rc.Validate();
    ADD_FAILURE() << "odd width accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "width: 641: allowed even [16, 4096]");
  }
  rc = RenderConfig{};
  rc.camera = static_cast<CameraKind>(7);
  EXPECT_THROW(rc.Validate(), std::invalid_argument);
  EXPECT_THROW(config::ParseChoice<CameraKind>("camera", "drone"), std::invalid_argument);
}

}  // namespace
}  // namespace quadloop::sim
