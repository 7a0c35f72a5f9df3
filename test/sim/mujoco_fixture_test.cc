// The sim tests' main (mujoco_test_main.cc) turns any MuJoCo warning into a test failure.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstring>
#include <memory>

#include "test/sim/mujoco_warnings.h"

namespace quadloop::test {
namespace {

// A free unit-mass box pushed with 1e20 N: MuJoCo warns of a bad qacc and resets the state.
void StepUnstableModel() {
  static const char* kXml =
      "<mujoco><worldbody><body><freejoint/><geom type='box' size='.1 .1 .1' mass='1'/>"
      "</body></worldbody></mujoco>";
  char error[256] = "";
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  ASSERT_EQ(mj_makeEmptyFileVFS(&vfs, "unstable.xml", static_cast<int>(std::strlen(kXml))), 0);
  std::memcpy(vfs.filedata[vfs.nfile - 1], kXml, std::strlen(kXml));
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(mj_loadXML("unstable.xml", &vfs, error, 256),
                                                 mj_deleteModel);
  mj_deleteVFS(&vfs);
  ASSERT_NE(m, nullptr) << error;
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m.get()), mj_deleteData);
  d->qfrc_applied[0] = 1e20;
  mj_step(m.get(), d.get());
  EXPECT_GT(d->warning[mjWARN_BADQACC].number, 0);
}

TEST(MuJoCoWarningFixture, AWarningFailsTheRunningTest) {
  EXPECT_NONFATAL_FAILURE(StepUnstableModel(), "MuJoCo warning");
}

TEST(MuJoCoWarningFixture, AnExpectedWarningIsCountedNotFailed) {
  ExpectMuJoCoWarnings expect;
  StepUnstableModel();
  EXPECT_GE(expect.count(), 1);
}

}  // namespace
}  // namespace quadloop::test
