#pragma once
// Sim tests fail on any MuJoCo warning (test/sim/mujoco_test_main.cc). A test that provokes
// warnings on purpose (a diverging simulation, say) holds this guard while it does.

namespace quadloop::test {

/// While alive, MuJoCo warnings are counted instead of failing the running test.
class ExpectMuJoCoWarnings {
 public:
  ExpectMuJoCoWarnings();
  ~ExpectMuJoCoWarnings();
  ExpectMuJoCoWarnings(const ExpectMuJoCoWarnings&) = delete;
  ExpectMuJoCoWarnings& operator=(const ExpectMuJoCoWarnings&) = delete;
  /// Warnings raised since this guard was made (by any thread).
  int count() const;

 private:
  int count_at_start_;
};

}  // namespace quadloop::test
