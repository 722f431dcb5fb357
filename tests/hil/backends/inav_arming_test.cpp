// How INAV HITL arms: the arm switch held low until the FC's flags allow it (against the virtual
// FC's latch), a held start whose altitude estimate never settles, and a board on USB, which
// drives real motors and is armed only with the propellers off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "../rig.hpp"
#include "neatpilot/hil/backends/inav_hitl_backend.hpp"
#include "neatpilot/hil/backends/inav_setup.hpp"
#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/hil/backends/loopback_link.hpp"
#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/hil/pilots/baseline_pilot.hpp"
#include "neatpilot/hil/session/session.hpp"
#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/sim/simulator.hpp"

namespace {

using hiltest::Rig;

// AUX1 as the FC saw it, with what blocked arming at that moment
class RcTap final : public msp::Transport {
 public:
  RcTap(msp::Transport& inner, const hil::VirtualFc& fc) : inner_(inner), fc_(fc) {}
  void write(std::span<const std::uint8_t> bytes) override {
    std::size_t pos = 0;
    while (pos < bytes.size()) {
      msp::DecodeEvent e;
      pos += decoder_.feed(bytes.subspan(pos), e);
      if (e != msp::DecodeEvent::Frame || decoder_.frame().cmd != msp::id::kSetRawRc) continue;
      const auto rc = msp::SetRawRc::decode(decoder_.frame().payload);
      if (!rc || fc_.core().armed()) continue;
      const bool high = rc->channel_us[4] > 1700;
      const auto blocking = fc_.core().armingDisableFlags() & ~hil::arming_block::kArmSwitch;
      if (high && blocking != 0) ++raised_while_blocked;
      if (high) ++raised;
    }
    inner_.write(bytes);
  }
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override {
    return inner_.read(out, timeout);
  }
  std::string describe() const override { return "rc tap"; }
  int raised = 0, raised_while_blocked = 0;

 private:
  msp::Transport& inner_;
  const hil::VirtualFc& fc_;
  msp::Decoder decoder_{msp::kMaxPayload};
};

// the virtual FC dressed as an INAV 9 board on USB (a MATEKF405): its variant, version and board
// replies rewritten, the rest as it says; with `altitude_cm`, its MSP_ALTITUDE always says that
class BoardDisguise final : public msp::Transport {
 public:
  explicit BoardDisguise(msp::Transport& inner, std::optional<std::int32_t> altitude_cm = {})
      : inner_(inner), altitude_cm_(altitude_cm) {}
  int altitude_replies = 0;
  void write(std::span<const std::uint8_t> bytes) override { inner_.write(bytes); }
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override {
    if (pending_.empty()) {
      std::array<std::uint8_t, 4096> raw{};
      const auto n = inner_.read(raw, timeout);
      std::size_t pos = 0;
      while (pos < n) {
        msp::DecodeEvent e;
        pos += decoder_.feed(std::span<const std::uint8_t>(raw.data() + pos, n - pos), e);
        if (e != msp::DecodeEvent::Frame) continue;
        const auto& f = decoder_.frame();
        std::array<std::uint8_t, 256> body{};
        msp::Writer w(body);
        std::span<const std::uint8_t> payload = f.payload;
        if (f.cmd == msp::id::kFcVariant) {
          msp::FcVariant{"INAV"}.encode(w);
          payload = w.written();
        } else if (f.cmd == msp::id::kFcVersion) {
          msp::FcVersion v;
          v.major = 9;
          v.encode(w);
          payload = w.written();
        } else if (f.cmd == msp::id::kInavStatus && f.direction == msp::Direction::Response) {
          // a board calibrates on its own sensors at power-on; a lockstep FC's clock moves
          // only with HITL frames, so its boot calibration is reported done here
          auto st = *msp::InavStatus::decode(f.payload);
          st.arming_flags &= ~(1u << 9);  // SENSORS_CALIBRATING
          st.encode(w);
          payload = w.written();
        } else if (f.cmd == msp::id::kAltitude && f.direction == msp::Direction::Response &&
                   altitude_cm_) {
          auto a = *msp::Altitude::decode(f.payload);
          a.altitude_cm = *altitude_cm_;
          a.encode(w);
          payload = w.written();
          ++altitude_replies;
        } else if (f.cmd == msp::id::kBoardInfo) {
          auto b = *msp::BoardInfo::decode(f.payload);
          b.board_id = "MF4S";
          b.target_name = "MATEKF405";
          b.encode(w);
          payload = w.written();
        }
        std::array<std::uint8_t, 512> frame{};
        const auto len = msp::encodeFrame({f.version, f.direction, f.cmd, f.flags}, payload, frame);
        pending_.insert(pending_.end(), frame.begin(), frame.begin() + *len);
      }
    }
    const auto k = std::min(out.size(), pending_.size());
    std::copy_n(pending_.begin(), k, out.begin());
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(k));
    return k;
  }
  std::string describe() const override { return "disguised vfc"; }

 private:
  msp::Transport& inner_;
  std::optional<std::int32_t> altitude_cm_;
  msp::Decoder decoder_{msp::kMaxPayload};
  std::vector<std::uint8_t> pending_;
};

// starts a backend that provisions the FC: after provisioning it asks for a reboot, and the
// next start finds it all set
void startProvisioned(hil::InavHitlBackend& backend, hil::VirtualFc& fc) {
  try {
    backend.start();
  } catch (const hil::FcNotReady&) {
    fc.reboot();
    backend.start();
  }
}

// an INAV board drives motors, so fly refuses it without --props-off; SITL and the virtual FC
// spin none
TEST(InavArming, ABoardOnUsbIsOneThatDrivesRealMotors) {
  Rig r;
  r.readyOnGround();
  hil::InavHitlBackend vfc(r.link, r.options());
  vfc.start();
  EXPECT_FALSE(vfc.mayDriveRealMotors());
  vfc.stop();
  hil::VirtualFc fc(r.rt, true);
  hil::LoopbackLink link(fc);
  BoardDisguise board_link(link);
  auto o = r.options();
  o.provision = true;  // the virtual FC lacks what a board needs only in name (the ANGLE range)
  hil::InavHitlBackend board(board_link, o);
  startProvisioned(board, fc);
  EXPECT_TRUE(board.mayDriveRealMotors());
  EXPECT_FALSE(board.isSitl());
  EXPECT_TRUE(fc.hitlActive());
  board.stop();  // what fly does when it refuses the board for want of --props-off
  EXPECT_FALSE(fc.core().armed());
  EXPECT_FALSE(fc.hitlActive());
}

// INAV's altitude estimate on the ground can stay off its baro for good (an accelerometer bias it
// does not calibrate in HITL): AUX1 waits for it a while, then arms anyway, inside the deadline
// of a held start
TEST(InavArming, AnAltitudeEstimateThatNeverSettlesDelaysAHeldStartButDoesNotStopIt) {
  Rig r;
  sim::InitialPose hover;
  hover.position_m = {0, 0, 1.5};
  r.sim.reset(hover, 3);
  r.fc.reboot();
  BoardDisguise board_link(r.link, 80);  // 0.8 m on the ground, every time it is asked
  auto o = r.options();
  o.provision = true;
  hil::InavHitlBackend board(board_link, o);
  startProvisioned(board, r.fc);
  hil::BaselinePilot pilot(r.rt.config, r.model);
  hil::SessionSpec spec;
  hil::HoldPoint task({0, 0, 1});
  spec.duration_s = 2;
  spec.hold_until_armed = true;
  spec.arm_at_s = 0;
  const auto result = hil::runSession(r.sim, board, pilot, task, spec, nullptr, nullptr);
  board.stop();
  EXPECT_EQ(result.end, hil::SessionEnd::Completed) << result.reason;
  EXPECT_TRUE(result.was_armed);
  // it asked for the altitude on every arming poll (ten a second) before it gave up waiting:
  // 3 s of them, then one at most with each of the mode polls of a 2 s flight
  EXPECT_GE(board_link.altitude_replies, 30);
  EXPECT_LE(board_link.altitude_replies, 30 + 25);
}

TEST(InavArming, AuxOneWaitsUntilNothingElseBlocksArming) {
  Rig r;
  r.readyOnGround();
  RcTap tap(r.link, r.fc);
  hil::InavHitlBackend backend(tap, r.options());
  backend.start();
  hil::BaselinePilot pilot(r.rt.config, r.model);
  hil::SessionSpec spec;
  hil::HoldPoint task({0, 0, 1});
  spec.duration_s = 3;
  spec.arm_at_s = 0;  // asked for at once: the FC is still calibrating then
  const auto result = hil::runSession(r.sim, backend, pilot, task, spec, nullptr, nullptr);
  backend.stop();
  EXPECT_TRUE(result.was_armed);
  EXPECT_EQ(result.end, hil::SessionEnd::Completed);
  EXPECT_GT(tap.raised, 0);
  EXPECT_EQ(tap.raised_while_blocked, 0);
}

TEST(InavArming, ALatchedSwitchIsLoweredAndRaisedAgain) {
  Rig r;
  r.readyOnGround();
  hil::InavHitlBackend backend(r.link, r.options());
  backend.start();
  // AUX1 raised by hand while the FC calibrates: the switch latches, as on INAV
  msp::Client hand(r.link);
  hil::FcSensors rest;
  rest.imu.specific_force_mps2 = {0, 0, sim::kStandardGravity};
  for (int i = 0; i < 50; ++i) {
    backend.sendRc(std::array<std::uint16_t, 8>{1500, 1500, 1000, 1500, 2000, 1000, 1000, 1000});
    backend.exchange(rest);
  }
  for (int i = 0; i < 3000 && !(r.fc.core().armingDisableFlags() & hil::arming_block::kArmSwitch);
       ++i) {
    backend.sendRc(std::array<std::uint16_t, 8>{1500, 1500, 1000, 1500, 2000, 1000, 1000, 1000});
    backend.exchange(rest);
  }
  ASSERT_TRUE(r.fc.core().armingDisableFlags() & hil::arming_block::kArmSwitch)
      << "the virtual FC did not latch: nothing to test";
  hil::BaselinePilot pilot(r.rt.config, r.model);
  hil::SessionSpec spec;
  hil::HoldPoint task({0, 0, 1});
  spec.duration_s = 4;
  spec.arm_at_s = 0;
  const auto result = hil::runSession(r.sim, backend, pilot, task, spec, nullptr, nullptr);
  backend.stop();
  EXPECT_TRUE(result.was_armed) << result.reason;
}

}  // namespace
