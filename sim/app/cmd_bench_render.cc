// quadloop bench render: frames per second of the off-screen renderer in the default corridor
// world at 640x480 and 1280x720, encoding included (render + readback + H.264 through ffmpeg into
// a temporary MP4), with the render-only and readback-only rates beside it. Prints one JSON
// object. The vehicle is moved along the corridor between frames (Simulator::Reset, not timed
// separately: microseconds) so that the encoder sees a moving image, with a representative
// overlay (paths, one lidar scan of hits, a few thousand map cells, funnel, tunnel, text).
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "config/param.h"
#include "sim/app/commands.h"
#include "sim/core/simulator.h"
#include "sim/render/render_context.h"
#include "sim/render/renderer.h"
#include "sim/render/video_writer.h"
#include "sim/scenario/config.h"
#include "sim/scenario/errors.h"

namespace quadloop::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct BenchRenderOptions {
  int frames = 120;
  std::string backend = "auto";
  std::string preset;  // empty: RenderConfig's default
  std::string quality = "fast";
  std::string camera = "chase";
};

double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// CPU time of this process (all threads, llvmpipe's included), s.
double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// CPU time of waited-for children (ffmpeg), s.
double ChildrenCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_CHILDREN, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double LoadAverage1m() {
  std::ifstream in("/proc/loadavg");
  double load = -1.0;
  in >> load;
  return load;
}

// Where the vehicle is at frame k: along the corridor centre at 2 m/s with a gentle weave.
Eigen::Vector3d BenchPosition(const sim::Simulator& sim, int k, double fps) {
  const double t = k / fps;
  const Eigen::Vector3d start = sim.mission_start();
  return start + Eigen::Vector3d(2.0 * t, 0.8 * std::sin(0.8 * t), 0.2 * std::sin(1.3 * t));
}

// An overlay of the size a closed-loop run shows: planned and flown paths, one full lidar scan
// of hits on the corridor walls, map cells along the walls, a funnel and a tunnel.
sim::RenderOverlay BenchOverlay(const sim::Simulator& sim) {
  sim::RenderOverlay o;
  const Eigen::Vector3d s = sim.mission_start(), g = sim.mission_goal();
  for (int i = 0; i <= 200; ++i) {
    const double u = i / 200.0;
    o.planned_path.push_back(s + u * (g - s) + Eigen::Vector3d(0, 0.8 * std::sin(6 * u), 0));
  }
  for (int i = 0; i <= 300; ++i) {
    const double u = 0.3 * i / 300.0;
    o.flown_path.push_back(s + u * (g - s) + Eigen::Vector3d(0, 0.7 * std::sin(6 * u), 0));
  }
  for (int i = 0; i < 1081; ++i) {
    const double a = (-135.0 + 0.25 * i) * M_PI / 180.0;
    const double y = std::sin(a) >= 0 ? 3.0 : -3.0;
    const double range = std::min(30.0, std::abs(y / std::sin(a) + 1e-9));
    o.lidar_hits.push_back(s + Eigen::Vector3d(range * std::cos(a), range * std::sin(a), 0.13));
  }
  o.cell_size = 0.1;
  for (int i = 0; i < 1500; ++i) {
    const double x = s.x() - 2.0 + 0.1 * i;
    o.occupied_cells.emplace_back(x, 3.0, 0.0);
    o.occupied_cells.emplace_back(x, -3.0, 0.0);
  }
  for (int i = 0; i <= 40; ++i) {
    o.funnel_centres.push_back(o.planned_path[i]);
    o.funnel_radii.push_back(0.15 + 0.005 * i);
    o.tunnel_centres.push_back(o.planned_path[i]);
  }
  o.tunnel_radius = 1.0;
  o.goal = g;
  o.planner_status = "success";
  return o;
}

// The sum over `frames` of the renderer's own timings (copy state, scene update, draw).
struct RenderOnly {
  sim::RenderTiming sum;
  double wall_s = 0.0;  // draw calls only
  double cpu_s = 0.0;   // this process over the whole loop
};

// Render only: scene update + draw + glFinish, the vehicle moved between frames.
RenderOnly MeasureRenderOnly(sim::Simulator* sim, sim::Renderer* renderer,
                             const sim::RenderConfig& config, int frames,
                             const sim::RenderOverlay& overlay) {
  RenderOnly out;
  const double cpu0 = ProcessCpuSeconds();
  for (int k = 0; k < frames; ++k) {
    sim->Reset(BenchPosition(*sim, k, config.fps));
    const auto t0 = Clock::now();
    renderer->Draw(overlay);
    out.wall_s += Seconds(t0);
    out.sum.copy_state_ms += renderer->timing().copy_state_ms;
    out.sum.update_scene_ms += renderer->timing().update_scene_ms;
    out.sum.render_ms += renderer->timing().render_ms;
  }
  out.cpu_s = ProcessCpuSeconds() - cpu0;
  return out;
}

// Readback only: the last drawn image, again and again; s.
double MeasureReadback(sim::Renderer* renderer, int frames, sim::Frame* frame) {
  double readback_s = 0.0;
  for (int k = 0; k < frames; ++k) {
    const auto t0 = Clock::now();
    renderer->ReadFrame(frame);
    readback_s += Seconds(t0);
  }
  return readback_s;
}

struct Encoded {
  double wall_s = 0.0;        // draw + readback + encode until the MP4 is closed, resets excluded
  double cpu_s = 0.0;         // this process
  double ffmpeg_cpu_s = 0.0;  // the encoder (a child process)
  long long video_bytes = -1;
};

// Everything: draw + readback + encode (ffmpeg on its own thread/process), until the MP4 is
// closed.
Encoded MeasureEncoded(sim::Simulator* sim, sim::Renderer* renderer,
                       const sim::RenderConfig& config, int frames,
                       const sim::RenderOverlay& overlay, const fs::path& dir, sim::Frame* frame) {
  const fs::path video = dir / ("bench_" + std::to_string(config.width) + "x" +
                                std::to_string(config.height) + ".mp4");
  sim::VideoOptions vo;
  vo.width = config.width;
  vo.height = config.height;
  vo.fps = config.fps;
  vo.preset = config.video_preset;
  vo.crf = config.video_crf;
  vo.threads = config.video_threads;
  const auto t0 = Clock::now();
  double reset_s = 0.0;
  const double cpu0 = ProcessCpuSeconds(), child0 = ChildrenCpuSeconds();
  {
    sim::Mp4Writer writer(video.string(), vo);
    for (int k = 0; k < frames; ++k) {
      const auto tr = Clock::now();
      sim->Reset(BenchPosition(*sim, k, config.fps));
      reset_s += Seconds(tr);
      renderer->Render(overlay, frame);
      writer.Write(*frame);
    }
    writer.Close();
  }
  Encoded out;
  out.wall_s = Seconds(t0) - reset_s;
  out.cpu_s = ProcessCpuSeconds() - cpu0;
  out.ffmpeg_cpu_s = ChildrenCpuSeconds() - child0;
  std::error_code ec;
  const auto bytes = fs::file_size(video, ec);
  if (!ec) out.video_bytes = static_cast<long long>(bytes);
  return out;
}

// The measurements of one size as the JSON row `bench render` prints (after width, height and
// setup_ms).
void AddRates(const RenderOnly& render_only, double readback_s, const Encoded& encoded, int frames,
              const sim::Renderer& renderer, nlohmann::ordered_json* j) {
  (*j)["fps"] = frames / encoded.wall_s;
  (*j)["fps_render_only"] = frames / render_only.wall_s;
  (*j)["fps_readback_only"] = frames / readback_s;
  (*j)["ms_per_frame"] = {{"total", 1e3 * encoded.wall_s / frames},
                          {"copy_state", render_only.sum.copy_state_ms / frames},
                          {"update_scene", render_only.sum.update_scene_ms / frames},
                          {"render", render_only.sum.render_ms / frames},
                          {"readback", 1e3 * readback_s / frames}};
  // CPU cost per frame, independent of how busy the machine is: this process (renderer,
  // llvmpipe threads, encoder feed) and ffmpeg. The fps a quiet 2-core machine would reach if
  // the work spread perfectly over both cores is 2 / (their sum): an upper estimate.
  const double cpu_ms = 1e3 * encoded.cpu_s / frames;
  const double ffmpeg_ms = 1e3 * encoded.ffmpeg_cpu_s / frames;
  (*j)["cpu_ms_per_frame"] = {{"render_only", 1e3 * render_only.cpu_s / frames},
                              {"renderer_process", cpu_ms},
                              {"ffmpeg", ffmpeg_ms}};
  (*j)["fps_estimate_2_idle_cores"] = 2000.0 / (cpu_ms + ffmpeg_ms);
  (*j)["overlay_geoms"] = renderer.overlay_geoms();
  (*j)["overlay_geoms_dropped"] = renderer.overlay_geoms_dropped();
  (*j)["video_bytes"] = encoded.video_bytes;
  (*j)["gl_renderer"] = renderer.context().gl_renderer();
  (*j)["backend"] = config::ToString(renderer.context().backend());
}

// One frame size: set up, warm up, then render only, readback only, and everything encoded.
nlohmann::ordered_json BenchOne(sim::Simulator* sim, const sim::RenderConfig& config, int frames,
                                const sim::RenderOverlay& overlay, const fs::path& dir) {
  nlohmann::ordered_json j;
  j["width"] = config.width;
  j["height"] = config.height;
  const auto t0 = Clock::now();
  sim::Renderer renderer(*sim, config);
  j["setup_ms"] = 1e3 * Seconds(t0);
  sim::Frame frame;
  for (int k = 0; k < 5; ++k) renderer.Render(overlay, &frame);  // warm-up (JIT of shaders)

  const RenderOnly render_only = MeasureRenderOnly(sim, &renderer, config, frames, overlay);
  const double readback_s = MeasureReadback(&renderer, frames, &frame);
  const Encoded encoded = MeasureEncoded(sim, &renderer, config, frames, overlay, dir, &frame);
  AddRates(render_only, readback_s, encoded, frames, renderer, &j);
  return j;
}

// The render settings of the command line; throws UserError "bench render: <key>: <value>:
// allowed ..." for a value outside a key's range.
sim::RenderConfig BenchRenderConfig(const BenchRenderOptions& opts) {
  sim::RenderConfig config;
  try {
    config.backend = config::ParseChoice<sim::RenderBackend>("backend", opts.backend);
    config.camera = config::ParseChoice<sim::CameraKind>("camera", opts.camera);
    config.quality = config::ParseChoice<sim::RenderQuality>("quality", opts.quality);
    if (!opts.preset.empty()) config.video_preset = opts.preset;
    config.Validate();
  } catch (const std::invalid_argument& e) {
    throw sim::UserError(std::string("bench render: ") + e.what());
  }
  return config;
}

}  // namespace

void RegisterBenchRenderCommand(CLI::App& bench) {
  auto opts = std::make_shared<BenchRenderOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "render",
      "Off-screen rendering speed in the corridor world at 640x480 and 1280x720: frames per "
      "second with H.264 encoding, render only and readback only (one JSON object)");
  cmd->add_option("--frames", opts->frames, "Frames per measurement, >= 1")->capture_default_str();
  cmd->add_option("--backend", opts->backend, "OpenGL back end: auto | osmesa | egl")
      ->capture_default_str();
  cmd->add_option("--preset", opts->preset,
                  "x264 preset (default: the render config's, ultrafast)");
  cmd->add_option("--quality", opts->quality, "Render quality: fast | nice")->capture_default_str();
  cmd->add_option("--camera", opts->camera, "Camera: chase | top | fixed")->capture_default_str();
  cmd->callback([opts] {
    if (opts->frames < 1) {
      throw sim::UserError("--frames: " + std::to_string(opts->frames) + ": allowed >= 1");
    }
    sim::RenderConfig config = BenchRenderConfig(*opts);
    const sim::ScenarioConfig scenario = sim::LoadScenario(sim::DefaultConfigPath());
    sim::Simulator sim(scenario);
    const sim::RenderOverlay overlay = BenchOverlay(sim);

    const fs::path dir =
        fs::temp_directory_path() / ("quadloop_bench_render_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    nlohmann::ordered_json out;
    out["benchmark"] = "render";
    out["world"] = scenario.world;
    out["frames"] = opts->frames;
    out["camera"] = config::ToString(config.camera);
    out["quality"] = config::ToString(config.quality);
    out["encoder"] = {{"codec", "libx264"},
                      {"preset", config.video_preset},
                      {"crf", config.video_crf},
                      {"threads", config.video_threads}};
    out["hardware_threads"] = std::thread::hardware_concurrency();
    out["load_average_1m_before"] = LoadAverage1m();
    nlohmann::ordered_json results = nlohmann::ordered_json::array();
    try {
      for (const auto& size : {std::pair<int, int>{640, 480}, std::pair<int, int>{1280, 720}}) {
        config.width = size.first;
        config.height = size.second;
        results.push_back(BenchOne(&sim, config, opts->frames, overlay, dir));
      }
    } catch (...) {
      fs::remove_all(dir);
      throw;
    }
    fs::remove_all(dir);
    out["load_average_1m_after"] = LoadAverage1m();
    out["backend"] = results[0]["backend"];
    out["gl_renderer"] = results[0]["gl_renderer"];
    out["results"] = results;
    out["target_fps_640x480"] = 60;
    out["meets_target"] = results[0]["fps"].get<double>() >= 60.0;
    std::cout << out.dump(2) << std::endl;
  });
}

}  // namespace quadloop::app
