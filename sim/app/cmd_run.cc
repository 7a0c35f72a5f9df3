// quadloop run: fly one scenario in closed loop and write its summary, logs (and video).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "sim/app/commands.h"
#include "sim/app/common_options.h"
#include "sim/loop/closed_loop.h"
#include "sim/loop/flight_io.h"
#include "sim/render/flight_video.h"
#include "sim/scenario/config.h"

namespace quadloop::app {

namespace {
struct RunOptions {
  ScenarioOptions scenario;
  std::string out = "out/run";
  std::string video;               // MP4 path
  std::string frames;              // PNG directory
  bool plan_trajectories = false;  // also write plan_trajectories.csv
};
}  // namespace

void RegisterRunCommand(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Fly one scenario in closed loop (default: the corridor); write scenario.yaml (the "
      "effective scenario: --config it to fly again), summary.json, log.csv, plans.csv, "
      "timing.csv to --out");
  AddScenarioOptions(cmd, &opts->scenario);
  cmd->add_option("--out", opts->out, "Output directory (created)")->capture_default_str();
  cmd->add_option("--video", opts->video,
                  "Render the flight to this MP4 (H.264; render.* keys set camera, size, fps)");
  cmd->add_option("--frames", opts->frames, "Render the flight as PNG frames into this directory");
  cmd->add_flag("--plan-trajectories", opts->plan_trajectories,
                "Also write plan_trajectories.csv: the trajectory each re-plan queued, sampled "
                "every 0.05 s (columns plan,action,t0,t,px,py,pz,vx,vy,vz; plan = row of "
                "plans.csv)");
  cmd->callback([opts] {
    const sim::ScenarioConfig config = LoadScenarioFromOptions(opts->scenario);
    std::error_code ec;
    std::filesystem::create_directories(opts->out, ec);
    if (ec || !std::filesystem::is_directory(opts->out)) {
      throw sim::UserError("--out " + opts->out + ": cannot create the directory: " + ec.message());
    }
    sim::ClosedLoop loop(config);
    // The effective scenario (world's start and goal, paths, seed), before the flight: a killed
    // run keeps its record.
    const sim::ScenarioConfig& flown = loop.config();
    sim::WriteFileAtomic(
        opts->out + "/scenario.yaml",
        sim::ScenarioToYaml(flown, "Effective scenario of the flight in this directory (from " +
                                       config.source +
                                       ", every key resolved).\n"
                                       "Fly it again: quadloop run --config scenario.yaml"));
    std::unique_ptr<sim::FlightVideo> video;
    if (!opts->video.empty() || !opts->frames.empty()) {
      const auto parent = std::filesystem::path(opts->video).parent_path();
      if (!opts->video.empty() && !parent.empty()) std::filesystem::create_directories(parent, ec);
      video = std::make_unique<sim::FlightVideo>(loop, config.render, opts->video, opts->frames);
      loop.on_step = [&video](const sim::ClosedLoop& l) { video->OnStep(l); };
    }
    sim::LogWriter log(opts->out + "/log.csv");
    sim::PlanWriter plans(opts->out + "/plans.csv");
    sim::TimingWriter timing(opts->out + "/timing.csv");
    std::unique_ptr<sim::PlanTrajectoryWriter> trajectories;
    if (opts->plan_trajectories) {
      trajectories =
          std::make_unique<sim::PlanTrajectoryWriter>(opts->out + "/plan_trajectories.csv", loop);
    }
    const sim::FlightSummary s = loop.Run([&](const sim::LogRow& r) { log.Write(r); },
                                          [&](const sim::PlanRecord& r) {
                                            plans.Write(r);
                                            timing.Write(r);
                                            if (trajectories) trajectories->Write(r);
                                          });
    if (video) video->Close();
    nlohmann::ordered_json j = sim::SummaryToJson(s);
    j["config"] = sim::ScenarioToJson(flown);
    sim::WriteFileAtomic(opts->out + "/summary.json", j.dump(2) + "\n");
    std::printf(
        "%s%s%s after %.2f s (sim) in %.2f s (wall, %.0fx real time): path %.1f m, min clearance "
        "%.2f m, tracking error rms %.3f m max %.3f m (funnel bound %.3f m), %d re-plans, %d "
        "failed -> %s/summary.json\n",
        sim::ToString(s.outcome), s.outcome == sim::Outcome::kCrash ? " cause " : "",
        s.outcome == sim::Outcome::kCrash ? sim::ToString(s.crash_cause) : "", s.sim_time_s,
        s.timing.wall_time_s, s.timing.real_time_factor, s.path_length_m, s.min_clearance_m,
        s.tracking_error_rms_m, s.tracking_error_max_m, s.funnel_bound_m, s.replans,
        s.plan_failures, opts->out.c_str());
    if (video) {
      std::printf("video: %d frames%s%s%s%s\n", video->frames(), opts->video.empty() ? "" : " -> ",
                  opts->video.c_str(), opts->frames.empty() ? "" : " -> ", opts->frames.c_str());
    }
  });
}

}  // namespace quadloop::app
