// Take off, hold, land: the quad starts on the ground disarmed; once the FC has armed the pilot
// climbs to the hover point, holds there (hold_s in all within arrival_radius_m of it), then
// follows a target that sinks at descent_mps to below the ground. At the touchdown the task
// lowers AUX1, the FC disarms, and the episode is done. The touchdown's vertical speed is the
// score that matters: "landed" means down, disarmed, slower than landing_speed_limit_mps and
// within landing_radius_m of the pad (below the hover point). A touchdown before the descent, an
// exit from the box, or not 0.2 m up takeoff_limit_s after arming fails the episode.
//
// A network that does not lift off changes nothing a flight measures, so selection would have
// nothing to act on until one happens to: the spool_up term measures how near the rotors came to
// lifting the quad while it rested (their thrust over its weight, at most 1; 1 once taken off).
//
// Terms (TA episode length; TF time in the air after taking off, a finished landing counting
// as flown to the end; P the integral of max(0, 1 - d / proximity_scale) to the moving target,
// 1 after the finish; v the touchdown speed):
// - flight_time: TF / TA * flight_time_reward
// - proximity: P / TA * proximity_reward
// - stages: stage_reward each for climbed, held (its share so far), touched down, disarmed
// - touchdown: down * max(0, 1 - v / touchdown_speed_scale_mps) * touchdown_reward
// - level: (1 - tilt / limit) * TF / TA * level_reward
// - spool_up: thrust / weight while resting (1 once taken off) * spool_up_reward
// - crash, boundary, deflection, alignment: the penalties of [fitness]
#pragma once

#include <array>
#include <string_view>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/tasks/episode_task.hpp"
#include "neatpilot/host/tasks/hover_task.hpp"

namespace host {

struct TakeoffLandTaskSpec {
  sim::Vec3 hover_m{0, 0, 1.5};
  double arrival_radius_m = 0.3;  // the climb ends within this of the hover point
  double hold_s = 5;
  double descent_mps = 0.3;
  double ground_z_m = 0.1;  // where the airframe rests (half its collision box): the target sinks
                            // to 0.3 m below it
  double landing_speed_limit_mps = 0.5;
  double landing_radius_m = 0.5;
  double touchdown_speed_scale_mps = 1.5;
  double proximity_scale_m = 2.0;
  double takeoff_limit_s = 3;
  double hover_rotor_speed_radps = 0;  // of the nominal airframe: sqrt(m g / (4 k_thrust))
  double flight_time_reward = 200, proximity_reward = 300, stage_reward = 100,
         touchdown_reward = 400, level_reward = 100, spool_up_reward = 100;
  FitnessSpec penalties;  // crash, boundary, deflection and alignment penalties of [fitness]
};

TakeoffLandTaskSpec takeoffLandTaskSpecFrom(const Config& c);

inline constexpr std::array<std::string_view, 10> kTakeoffLandFitnessTermNames{
    "flight_time", "proximity", "stages",   "touchdown",  "level",
    "spool_up",    "crash",     "boundary", "deflection", "alignment"};

class TakeoffLandTask final : public EpisodeTask {
 public:
  enum class Stage { Climb, Hold, Descend, Down, Disarmed };

  TakeoffLandTask(const TakeoffLandTaskSpec& spec, const hil::SessionSpec& session)
      : spec_(spec), session_(session) {}
  void begin(const sim::SimState& start) override;
  const sim::Vec3& target() const override { return target_; }
  hil::TaskVerdict onStep(const hil::TaskStep& step) override;
  bool armSwitchHigh() const override { return stage_ < Stage::Down; }
  const char* failure() const override { return failure_; }
  FitnessBreakdown score(const hil::SessionResult& result) const override;
  std::vector<TaskMeasure> measures() const override;

  Stage stage() const { return stage_; }
  double touchdownSpeedMps() const { return touchdown_mps_; }  // below 0 until down

 private:
  const TakeoffLandTaskSpec& spec_;
  const hil::SessionSpec& session_;
  Stage stage_ = Stage::Climb;
  sim::Vec3 target_{0, 0, 0};
  double hold_s_ = 0;
  double touchdown_mps_ = -1;
  double touchdown_offset_m_ = -1;  // horizontal, from the pad
  double finish_s_ = -1;
  double proximity_s_ = 0;
  double airborne_s_ = 0;  // before the touchdown
  double armed_s_ = 0;     // armed and not yet taken off
  bool took_off_ = false;
  bool touched_early_ = false;  // before the descent: a crash
  double spool_up_ = 0;
  std::uint32_t touchdowns_at_begin_ = 0;
  hil::DistanceTracker distance_;
  const char* failure_ = "";
};

}  // namespace host
