// The main() of every sim test binary: any MuJoCo warning (mju_warning, raised for example by
// mj_warning on an unstable simulation or a full contact buffer) fails the test that was running,
// as MuJoCo's own test/fixture.h does. A test that provokes warnings on purpose holds a
// test::ExpectMuJoCoWarnings for that scope (test/sim/mujoco_warnings.h).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <atomic>
#include <string>

#include "test/sim/mujoco_warnings.h"

namespace quadloop::test {
namespace {

std::atomic<int> g_expecting{0};
std::atomic<int> g_expected_count{0};

void FailOnWarning(const char* message) {
  if (g_expecting.load() > 0) {
    g_expected_count.fetch_add(1);
    return;
  }
  ADD_FAILURE() << "MuJoCo warning: " << message;
}

}  // namespace

ExpectMuJoCoWarnings::ExpectMuJoCoWarnings() : count_at_start_(g_expected_count.load()) {
  g_expecting.fetch_add(1);
}
ExpectMuJoCoWarnings::~ExpectMuJoCoWarnings() { g_expecting.fetch_sub(1); }
int ExpectMuJoCoWarnings::count() const { return g_expected_count.load() - count_at_start_; }

}  // namespace quadloop::test

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  mju_user_warning = quadloop::test::FailOnWarning;
  return RUN_ALL_TESTS();
}
