// ControllerConfig: defaults valid, Validate messages, Serialize key list.
#include "controller/controller_config.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace quadloop::controller {
namespace {

// Records the keys an archive is shown, descending into nested structs.
struct KeyRecorder {
  std::vector<std::string> keys;
  std::string prefix;
  template <typename T>
  void Visit(const char* key, T* value, const config::Param& = {}) {
    if constexpr (std::is_class_v<T> && !std::is_same_v<T, std::string> &&
                  !std::is_same_v<T, Eigen::Vector3d>) {
      KeyRecorder inner;
      inner.prefix = prefix + key + ".";
      value->Serialize(&inner);
      keys.insert(keys.end(), inner.keys.begin(), inner.keys.end());
    } else {
      keys.push_back(prefix + key);
    }
  }
};

TEST(ControllerConfigTest, DefaultsAreValid) {
  EXPECT_NO_THROW(ControllerConfig{}.Validate());
  EXPECT_EQ(ControllerConfig{}.rate_hz, 500.0);
  EXPECT_EQ(ControllerConfig{}.estimate_noise.position_sigma_m, 0.0);
}

TEST(ControllerConfigTest, SerializeListsEveryKeyInOrder) {
  ControllerConfig c;
  KeyRecorder rec;
  c.Serialize(&rec);
  const std::vector<std::string> expected = {"rate_hz",
                                             "kp",
                                             "kd",
                                             "k_R",
                                             "k_w",
                                             "max_tilt_deg",
                                             "thrust_headroom",
                                             "feed_forward_rates",
                                             "estimate_noise.position_sigma_m",
                                             "estimate_noise.velocity_sigma_mps",
                                             "estimate_noise.attitude_sigma_rad"};
  EXPECT_EQ(rec.keys, expected);
}

std::string ValidateMessage(const ControllerConfig& c) {
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerConfigTest, ValidateNamesKeyValueAndRange) {
  ControllerConfig c;
  c.rate_hz = -1;
  EXPECT_EQ(ValidateMessage(c), "rate_hz: -1: allowed > 0");
  c = ControllerConfig();
  c.kd = Eigen::Vector3d(1, 0, 1);
  EXPECT_EQ(ValidateMessage(c), "kd: [1, 0, 1]: allowed each > 0");
  c = ControllerConfig();
  c.max_tilt_deg = 90;
  EXPECT_EQ(ValidateMessage(c), "max_tilt_deg: 90: allowed (0, 80]");
  c = ControllerConfig();
  c.thrust_headroom = 0.5;
  EXPECT_EQ(ValidateMessage(c), "thrust_headroom: 0.5: allowed [0, 0.45]");
  c = ControllerConfig();
  c.estimate_noise.velocity_sigma_mps = -0.1;
  EXPECT_EQ(ValidateMessage(c), "estimate_noise.velocity_sigma_mps: -0.1: allowed >= 0");
}

}  // namespace
}  // namespace quadloop::controller
