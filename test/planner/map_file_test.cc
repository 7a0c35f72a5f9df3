// Benchmark map loader (planner/map_file.h) and MapConfig (planner/map_config.h).
#include "planner/map_file.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>

#include "planner/map_config.h"

namespace quadloop::planner {
namespace {

std::string BenchmarkMap(const std::string& name) {
  return std::string(QUADLOOP_MAPS_DIR) + "/" + name;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseMapFile(text, "maps/x.yaml");
  } catch (const MapError& e) {
    return e.what();
  }
  return "(no error)";
}

constexpr const char* kSmall2d =
    "- start: [0.5, 1.5]\n"
    "- goal: [2.5, 0.5]\n"
    "- origin: [0, 0]\n"
    "- dim: [3, 2]\n"
    "- resolution: 1\n"
    "- data: [0, 100, -1, 100, 0, 0]\n";

TEST(MapFileTest, ParsesSmall2d) {
  const MapFile m = ParseMapFile(kSmall2d, "small");
  EXPECT_EQ(m.grid.dim(), 2);
  EXPECT_EQ(m.grid.size(), Eigen::Vector3i(3, 2, 1));
  EXPECT_EQ(m.start, Eigen::Vector3d(0.5, 1.5, 0));
  EXPECT_EQ(m.goal, Eigen::Vector3d(2.5, 0.5, 0));
  const std::vector<std::int8_t> expected{kFree, kOccupied, kUnknown, kOccupied, kFree, kFree};
  EXPECT_EQ(m.grid.data(), expected);
}

TEST(MapFileTest, AcceptsCommentsMultilineListsAndNegativeFree) {
  const MapFile m = ParseMapFile(
      "---\n# a comment\n- start: [0.5, 1.5, 0.5]   # trailing comment\n\n- goal: [2.5, 0.5, 0.5]\n"
      "- origin: [0, 0, -1e-1]\n- dim: [1, 2, 2]\n- resolution: 0.5\n"
      "- data: [0,\n   -3, 100.0,\n  -1]\n",
      "m");
  EXPECT_EQ(m.grid.dim(), 3);
  EXPECT_DOUBLE_EQ(m.grid.origin().z(), -0.1);
  const std::vector<std::int8_t> expected{kFree, kFree, kOccupied, kUnknown};
  EXPECT_EQ(m.grid.data(), expected);
}

TEST(MapFileTest, RoundTripRandomGrids) {
  std::mt19937_64 rng(3);
  for (int dim : {2, 3}) {
    MapFile m;
    const Eigen::Vector3i size(17, 9, dim == 3 ? 5 : 1);
    m.grid = OccupancyGrid(dim, Eigen::Vector3d(-1.25, 0.1, dim == 3 ? 0.20000000298023224 : 0),
                           size, 0.05);
    for (auto& v : m.grid.mutable_data()) {
      const int r = static_cast<int>(rng() % 3);
      v = r == 0 ? kFree : r == 1 ? kOccupied : kUnknown;
    }
    m.start = Eigen::Vector3d(0.1234567890123, -2.0, dim == 3 ? 1.0 / 3.0 : 0.0);
    m.goal = Eigen::Vector3d(3.0, 1e-3, dim == 3 ? 0.7 : 0.0);
    const std::string path = ::testing::TempDir() + "quadloop_map_roundtrip.yaml";
    SaveMapFile(path, m);
    const MapFile back = LoadMapFile(path);
    std::remove(path.c_str());
    EXPECT_EQ(back.grid.dim(), dim);
    EXPECT_EQ(back.grid.size(), size);
    EXPECT_EQ(back.grid.origin(), m.grid.origin());  // exact: round-trip precision
    EXPECT_EQ(back.grid.resolution(), m.grid.resolution());
    EXPECT_EQ(back.start, m.start);
    EXPECT_EQ(back.goal, m.goal);
    EXPECT_EQ(back.grid.data(), m.grid.data());
  }
}

TEST(MapFileTest, ErrorsNameFileKeyValueAndAllowed) {
  const std::string base = kSmall2d;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = base;
    s.replace(s.find(from), from.size(), to);
    return ErrorOf(s);
  };
  EXPECT_EQ(replace("dim: [3, 2]", "dim: [0, 5]"),
            "maps/x.yaml: dim: [0, 5]: allowed positive integers");
  EXPECT_EQ(replace("dim: [3, 2]", "dim: [3, 2.5]"),
            "maps/x.yaml: dim: [3, 2.5]: allowed positive integers");
  EXPECT_EQ(replace("0, 100, -1, 100, 0, 0", "0, 100, -1"),
            "maps/x.yaml: data: 3 values: allowed exactly nx*ny = 3*2 = 6 values");
  EXPECT_EQ(replace("resolution: 1", "resolution: -0.1"),
            "maps/x.yaml: resolution: -0.1: allowed a positive number");
  EXPECT_NE(replace("-1, 100, 0, 0]", "-1, 57, 0, 0]").find("data: value 57 at index 3"),
            std::string::npos);
  EXPECT_NE(replace("-1, 100, 0, 0]", "-1, abc, 0, 0]").find("data: value 'abc' at index 3"),
            std::string::npos);
  EXPECT_NE(replace("start: [0.5, 1.5]", "start: [0.5, 1.5, 2]")
                .find("start: [0.5, 1.5, 2]: allowed 2 numbers"),
            std::string::npos);
  // Missing key, wrong order, unknown key, trailing garbage.
  EXPECT_NE(replace("- goal: [2.5, 0.5]\n", "").find("goal: missing key"), std::string::npos);
  EXPECT_NE(
      replace("- goal: [2.5, 0.5]\n- origin: [0, 0]\n", "- origin: [0, 0]\n- goal: [2.5, 0.5]\n")
          .find("goal: missing key (found origin on line 2)"),
      std::string::npos);
  EXPECT_NE(replace("goal:", "gaol:").find("line 2: gaol: unknown key (expected goal)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(base + "- start: [1, 2]\n").find("after data"), std::string::npos);
  EXPECT_NE(ErrorOf("").find("start: missing key"), std::string::npos);
  // Every message starts with the file name.
  EXPECT_EQ(ErrorOf("garbage").rfind("maps/x.yaml: ", 0), 0u);
}

TEST(MapFileTest, MissingFileThrowsMapError) {
  try {
    LoadMapFile("/nonexistent/quadloop.yaml");
    FAIL() << "no throw";
  } catch (const MapError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/quadloop.yaml"), std::string::npos);
  }
}

// Every prefix of a valid file, and random byte corruptions, must throw MapError (or parse),
// never crash or hang.
TEST(MapFileTest, TruncatedAndGarbageInputsThrowCleanly) {
  const std::string good = kSmall2d;
  for (std::size_t n = 0; n + 1 < good.size(); ++n) {  // all but the final newline
    const std::string prefix = good.substr(0, n);
    EXPECT_THROW(ParseMapFile(prefix, "t"), MapError) << "prefix of " << n << " bytes";
  }
  std::mt19937_64 rng(5);
  int parsed = 0, rejected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string s = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) s[rng() % s.size()] = static_cast<char>(rng() % 256);
    try {
      const MapFile m = ParseMapFile(s, "g");
      ASSERT_EQ(m.grid.num_cells(), m.grid.size().prod());
      ++parsed;
    } catch (const MapError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 2000);
  // Pure random bytes, and a dim that promises a huge grid with a short data list.
  for (int trial = 0; trial < 200; ++trial) {
    std::string s(rng() % 300, ' ');
    for (char& ch : s) ch = static_cast<char>(rng() % 256);
    EXPECT_THROW(ParseMapFile(s, "r"), MapError);
  }
  EXPECT_THROW(ParseMapFile("- start: [0, 0]\n- goal: [0, 0]\n- origin: [0, 0]\n"
                            "- dim: [1000000, 2000]\n- resolution: 1\n- data: [0]\n",
                            "huge"),
               MapError);
}

TEST(MapFileTest, LoadsBenchmarkCorridorMap) {
  const MapFile m = LoadMapFile(BenchmarkMap("corridor.yaml"));
  EXPECT_EQ(m.grid.dim(), 2);
  EXPECT_EQ(m.grid.size(), Eigen::Vector3i(799, 199, 1));
  EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.05);
  EXPECT_EQ(m.grid.origin(), Eigen::Vector3d(0, -5, 0));
  EXPECT_EQ(m.start, Eigen::Vector3d(2.5, -3.5, 0));
  EXPECT_EQ(m.goal, Eigen::Vector3d(37, 2.5, 0));
  // Walls on the border, start and goal free in the raw map.
  EXPECT_EQ(m.grid.At(Eigen::Vector3i(0, 0, 0)), kOccupied);
  EXPECT_EQ(m.grid.At(Eigen::Vector3i(798, 198, 0)), kOccupied);
  EXPECT_EQ(m.grid.At(Eigen::Vector3i(400, 0, 0)), kOccupied);
  // Its free space is stored as -1 (unknown, kept): 123934 unknown and 35067 occupied cells.
  EXPECT_EQ(m.grid.At(m.grid.CellOf(m.start)), kUnknown);
  EXPECT_EQ(m.grid.At(m.grid.CellOf(m.goal)), kUnknown);
  EXPECT_EQ(std::count(m.grid.data().begin(), m.grid.data().end(), kUnknown), 123934);
  EXPECT_EQ(std::count(m.grid.data().begin(), m.grid.data().end(), kOccupied), 35067);
}

TEST(MapFileTest, TruncatedBenchmarkMapThrows) {
  std::ifstream in(BenchmarkMap("corridor.yaml"), std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(text.size(), 600000u);
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t cut = rng() % (text.size() - 2);
    try {
      ParseMapFile(text.substr(0, cut), "corridor.yaml");
      FAIL() << "cut at " << cut;
    } catch (const MapError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("corridor.yaml: ", 0), 0u);
    }
  }
}

TEST(MapFileTest, LoadsBenchmarkSkirMap) {
  const auto t0 = std::chrono::steady_clock::now();
  const MapFile m = LoadMapFile(BenchmarkMap("skir.yaml"));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("load_ms", std::to_string(ms));
  EXPECT_EQ(m.grid.dim(), 3);
  EXPECT_EQ(m.grid.size(), Eigen::Vector3i(99, 99, 54));
  EXPECT_DOUBLE_EQ(m.grid.resolution(), 0.1);
  EXPECT_EQ(m.grid.origin(), Eigen::Vector3d(0, 0, 0.20000000298023224));
  EXPECT_EQ(m.start, Eigen::Vector3d(5.5, 5.5, 0.5));
  EXPECT_EQ(m.goal, Eigen::Vector3d(1.5, 1.5, 5.5));
  EXPECT_EQ(m.grid.At(Eigen::Vector3i(0, 0, 0)), kOccupied);
  EXPECT_EQ(m.grid.At(m.grid.CellOf(m.start)), kFree);
  EXPECT_EQ(m.grid.At(m.grid.CellOf(m.goal)), kFree);
  EXPECT_EQ(std::count(m.grid.data().begin(), m.grid.data().end(), kFree), 478845);
  EXPECT_EQ(std::count(m.grid.data().begin(), m.grid.data().end(), kOccupied), 50409);
}

TEST(MapConfigTest, DefaultsValidateAndBadValuesNameKey) {
  MapConfig c;
  EXPECT_NO_THROW(c.Validate());
  EXPECT_DOUBLE_EQ(c.resolution, 0.1);
  c.resolution = -1;
  try {
    c.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "resolution: -1: allowed [0.01, 2]");
  }
  c = MapConfig{};
  c.height_m = 0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = MapConfig{};
  c.window_size_m = 0.2;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
}

// Serialize visits every key once, in order.
struct KeyRecorder {
  std::vector<std::string> keys;
  template <typename T>
  void Visit(const char* key, T*, const config::Param& = {}) {
    keys.push_back(key);
  }
};

TEST(MapConfigTest, SerializeListsKeysInOrder) {
  MapConfig c;
  KeyRecorder r;
  c.Serialize(&r);
  const std::vector<std::string> expected{"resolution",    "window_size_m", "height_m",
                                          "body_free",     "fence",         "free_rays",
                                          "distance_cap_m"};
  EXPECT_EQ(r.keys, expected);
}

TEST(MapConfigTest, DistanceCapAutoIsExactIn2dAndOneMetreIn3d) {
  MapConfig c;
  EXPECT_EQ(c.DistanceCapM(2), std::numeric_limits<double>::infinity());
  EXPECT_EQ(c.DistanceCapM(3), 1.0);
  c.distance_cap_m = 2.5;
  EXPECT_EQ(c.DistanceCapM(2), 2.5);
  EXPECT_EQ(c.DistanceCapM(3), 2.5);
}

}  // namespace
}  // namespace quadloop::planner
