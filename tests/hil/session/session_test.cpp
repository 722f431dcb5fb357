// The session loop with scripted FCs: the accelerometer an FC at 100 Hz reads, and flights that
// the FC lets go of or never arms, which never end as completed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "../rig.hpp"
#include "neatpilot/hil/backends/fc_backend.hpp"
#include "neatpilot/hil/pilots/baseline_pilot.hpp"
#include "neatpilot/hil/session/session.hpp"

namespace {

using hiltest::Rig;

// a backend whose FC arms, then lets go after a while; or never arms
class ScriptedFc final : public hil::FcBackend {
 public:
  ScriptedFc(int arm_at, int disarm_at) : arm_at_(arm_at), disarm_at_(disarm_at) {}
  std::string describe() const override { return "scripted"; }
  bool lockstep() const override { return true; }
  double periodS() const override { return 0.001; }
  void start() override {}
  hil::FcOutput exchange(const hil::FcSensors&) override {
    ++n_;
    hil::FcOutput o;
    o.armed = arm_at_ >= 0 && n_ >= arm_at_ && (disarm_at_ < 0 || n_ < disarm_at_);
    o.motors.fill(o.armed ? 0.6 : 0.0);
    return o;
  }
  void sendRc(std::span<const std::uint16_t>) override {}
  void stop() noexcept override {}
  msp::ClientStats linkStats() const override { return {}; }
  std::string disarmReason() const override { return "FAILSAFE RX_LINK"; }
  std::string armingBlockers() const override { return arm_at_ < 0 ? "RC_LINK" : ""; }
  bool mayDriveRealMotors() const override { return false; }

 private:
  int arm_at_, disarm_at_, n_ = 0;
};

// an FC that never arms and keeps the vertical accelerometer readings it was sent
class AccRecordingFc final : public hil::FcBackend {
 public:
  explicit AccRecordingFc(double period_s) : period_s_(period_s) {}
  std::string describe() const override { return "recording"; }
  bool lockstep() const override { return true; }
  double periodS() const override { return period_s_; }
  void start() override {}
  hil::FcOutput exchange(const hil::FcSensors& s) override {
    acc_z.push_back(s.imu.specific_force_mps2.z());
    return {};
  }
  void sendRc(std::span<const std::uint16_t>) override {}
  void stop() noexcept override {}
  msp::ClientStats linkStats() const override { return {}; }
  bool mayDriveRealMotors() const override { return false; }
  std::vector<double> acc_z;

 private:
  double period_s_;
};

double spreadAfter(const std::vector<double>& v, std::size_t skip) {
  double sum = 0, sq = 0;
  for (std::size_t i = skip; i < v.size(); ++i) sum += v[i], sq += v[i] * v[i];
  const double n = static_cast<double>(v.size() - skip);
  return std::sqrt(sq / n - (sum / n) * (sum / n));
}

TEST(Session, AnFcReadingAt100HzGetsTheAccelerometerMeanOverItsPeriod) {
  Rig r;
  r.env.imu.acc_noise_density = 0.004;  // 0.126 m/s^2 per sample at 1 kHz
  sim::Simulator noisy{r.model, r.env};
  sim::InitialPose p;
  p.position_m = {0, 0, 0.1};
  hil::SessionSpec spec;
  hil::HoldPoint task({0, 0, 1});
  spec.duration_s = 20;
  spec.arm_at_s = 100;
  hil::CentredSticksPilot pilot;
  AccRecordingFc every_step(0.001), every_second(0.002), every_tenth(0.01);
  for (auto* fc : {&every_step, &every_second, &every_tenth}) {
    noisy.reset(p, 3);
    hil::runSession(noisy, *fc, pilot, task, spec, nullptr, nullptr);
  }
  ASSERT_EQ(every_tenth.acc_z.size(), 2000u);
  // past the touchdown, the sensor sits still: what spreads is the noise
  const double full_rate = spreadAfter(every_step.acc_z, 2000);
  const double tenth = spreadAfter(every_tenth.acc_z, 200);
  EXPECT_NEAR(full_rate, 0.004 * std::sqrt(1000.0), 0.01);
  EXPECT_NEAR(tenth / full_rate, 1 / std::sqrt(10.0), 0.05);
  // at 500 Hz (SITL's rate) the last sample, as it is
  EXPECT_NEAR(spreadAfter(every_second.acc_z, 1000) / full_rate, 1.0, 0.1);
}

TEST(Session, AnFcThatLetsGoOrNeverArmsIsNeverACompletedFlight) {
  Rig r;
  hil::SessionSpec spec;
  hil::HoldPoint task({0, 0, 1});
  spec.duration_s = 3;
  hil::CentredSticksPilot pilot;
  r.ground();
  ScriptedFc disarms(900, 1500);
  auto result = hil::runSession(r.sim, disarms, pilot, task, spec, nullptr, nullptr);
  EXPECT_EQ(result.end, hil::SessionEnd::FcDisarmed);
  EXPECT_EQ(result.reason, "FAILSAFE RX_LINK");
  EXPECT_NEAR(result.flown_s, 1.5, 0.01);
  r.ground();
  ScriptedFc never(-1, -1);
  result = hil::runSession(r.sim, never, pilot, task, spec, nullptr, nullptr);
  EXPECT_EQ(result.end, hil::SessionEnd::NotArmed);
  EXPECT_NE(result.reason.find("RC_LINK"), std::string::npos) << result.reason;
  r.ground();
  ScriptedFc fine(900, -1);
  EXPECT_EQ(hil::runSession(r.sim, fine, pilot, task, spec, nullptr, nullptr).end,
            hil::SessionEnd::Completed);
}

}  // namespace
