// quadloop montecarlo --videos K --crash-videos: the chosen trials are re-flown with video, and
// the re-flown flights are the recorded ones.
#include <gtest/gtest.h>

#include <filesystem>

#include "test/sim/test_util.h"

namespace quadloop {
namespace {

TEST(MonteCarloVideoTest, RendersTheFirstTrialsOfEachCellAndTheyMatchTheRecord) {
  const auto dir = test::TempDir("mc_videos");
  const test::CommandResult r = test::RunQuadloop(
      "montecarlo --config config/montecarlo_ci.yaml --trials 1 --jobs 2 --no-plot --quiet "
      "--videos 1 --crash-videos --set render.width=160 --set render.height=120 "
      "--set render.fps=5 --out " +
      (dir / "mc").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.find("DIFFERS"), std::string::npos) << r.output;
  int videos = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "mc" / "videos")) {
    EXPECT_EQ(e.path().extension(), ".mp4");
    EXPECT_GT(std::filesystem::file_size(e.path()), 1000u);
    ++videos;
  }
  // montecarlo_ci.yaml has 2 variants x 1 level: one video per cell.
  EXPECT_EQ(videos, 2);
}

}  // namespace
}  // namespace quadloop
