// Hover at one point: the quadcopter paper's task and its fitness, eleven terms, seven rewards
// and four penalties, over the measured values of one episode. The weights are configuration
// ([fitness]).
//
// Measured (per episode): TA episode length; TF time flown before a crash ended it; TH time
// within the hover radius of the target; TZ the same for the target height alone; P the
// integral of proximity max(0, 1 - d / proximity scale); final distance; max tilt; crash;
// boundary exit; deflection and alignment event counts.
//
//   Ft1 = TF / TA * flight_time_reward          Ft7  = (1 - tilt / limit) * TF / TA * level_reward
//   Ft2 = completed * survival_reward           Ft8  = -crashed * crash_penalty
//   Ft3 = TZ / TA * altitude_time_reward        Ft9  = -left box * boundary_penalty
//   Ft4 = TH / TA * hover_time_reward           Ft10 = -deflections * deflection_penalty
//   Ft5 = P / TA * proximity_reward             Ft11 = -alignment events * alignment_penalty
//   Ft6 = completed * (1 - d_final / scale) * final_position_reward
//
// Ft4 is the paper's "(TH/TA * 100) * TH_r" read as a fraction (TH/TA) * TH_r: printed with the
// factor 100 no pilot could score the paper's reported ~1,000, read as a fraction the rewards
// add up to 1,520 at the defaults and the paper's curves fit. The paper's Table 2 values are
// not reproduced here; the defaults are ours, chosen so that the rewards total 1,520.
#pragma once

#include <array>
#include <string_view>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/tasks/episode_task.hpp"

namespace host {

struct FitnessSpec {
  double flight_time_reward = 300, survival_reward = 200, altitude_time_reward = 100,
         hover_time_reward = 500, proximity_reward = 200, final_position_reward = 100,
         level_reward = 120;
  double crash_penalty = 300, boundary_penalty = 200, deflection_penalty = 20,
         alignment_penalty = 20;
  double hover_fraction = 0.5;  // "hovered": completed, and this fraction of TA near the target
};

FitnessSpec fitnessSpecFrom(const Config& c);

struct HoverTaskSpec {
  sim::Vec3 target_m{0, 0, 1.5};
  double hover_radius_m = 0.3;
  double proximity_scale_m = 2.0;  // proximity falls linearly from 1 at the target to 0 here
  FitnessSpec fitness;
};

HoverTaskSpec hoverTaskSpecFrom(const Config& c);

inline constexpr std::size_t kHoverFitnessTerms = 11;
inline constexpr std::array<std::string_view, kHoverFitnessTerms> kHoverFitnessTermNames{
    "ft1_flight_time", "ft2_survival",       "ft3_altitude_time", "ft4_hover_time",
    "ft5_proximity",   "ft6_final_position", "ft7_level",         "ft8_crash",
    "ft9_boundary",    "ft10_deflection",    "ft11_alignment"};

/// What a hover episode measures beyond the session's flight events.
struct HoverMeasures {
  double time_near_target_s = 0;    // within hover_radius_m
  double time_near_altitude_s = 0;  // within hover_radius_m of the target height
  double proximity_s = 0;           // integral of max(0, 1 - distance / proximity_scale_m)
  hil::DistanceTracker distance;
};

/// The eleven terms; `duration_s` is TA, `deflection_limit_deg` the tilt of no level reward.
FitnessBreakdown hoverFitness(const hil::SessionResult& r, const HoverMeasures& m,
                              double duration_s, double deflection_limit_deg,
                              const HoverTaskSpec& spec);

class HoverTask final : public EpisodeTask {
 public:
  HoverTask(const HoverTaskSpec& spec, const hil::SessionSpec& session)
      : spec_(spec), session_(session) {}
  void begin(const sim::SimState&) override { m_ = HoverMeasures{}; }
  const sim::Vec3& target() const override { return spec_.target_m; }
  hil::TaskVerdict onStep(const hil::TaskStep& step) override;
  const char* failure() const override { return failure_; }
  FitnessBreakdown score(const hil::SessionResult& result) const override;
  std::vector<TaskMeasure> measures() const override;

 private:
  const HoverTaskSpec& spec_;
  const hil::SessionSpec& session_;
  HoverMeasures m_;
  const char* failure_ = "";
};

}  // namespace host
