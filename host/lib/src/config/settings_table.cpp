// The one table of settings, which the INI loader, validation and dump-config read: the rows
// each file declares beside the struct fields they fill (settings_binding.hpp), and here the
// settings read one by one (text, choices, vectors' components), sorted by key. The [airframe]
// defaults are the x500 of configs/airframes/x500.ini.
#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "neatpilot/host/config/config.hpp"

namespace host {

// each in the file whose structs those settings fill
void appendSimSettings(std::vector<SettingSpec>& out);
void appendTrainingSettings(std::vector<SettingSpec>& out);
void appendHoverSettings(std::vector<SettingSpec>& out);
void appendWaypointSettings(std::vector<SettingSpec>& out);
void appendTakeoffLandSettings(std::vector<SettingSpec>& out);
void appendFcSettings(std::vector<SettingSpec>& out);

namespace {

using T = SettingType;

struct ReadSetting {
  std::string_view key;
  SettingType type;
  std::string_view default_value;
  double min = 0;
  double max = 0;
  std::string_view unit;
  std::string_view help;
};

constexpr std::array kReadSettings{
    ReadSetting{"airframe.name", T::String, "x500", 0, 0, "", "shown in logs and reports"},
    ReadSetting{"bench.closed_loop_seconds", T::Double, "450", 1, 1e6, "s",
                "simulated seconds of loopback flight in the closed-loop benchmark"},
    ReadSetting{"bench.msp_frames", T::Int, "2000000", 1000, 1e9, "frames",
                "frames encoded and decoded per MSP benchmark pass"},
    ReadSetting{"bench.physics_seconds", T::Double, "600", 1, 1e6, "s",
                "simulated seconds per thread in the physics benchmark"},
    ReadSetting{"blackbox.rate_denom", T::Int, "1", 1, 32, "",
                "blackbox logs: a frame every so many FC loops (Betaflight's blackbox rate "
                "denominator; 1 logs every loop)"},
    ReadSetting{"fc.inav_pitch_cd", T::Double, "60", 0, 2000, "",
                "fc.model = inav: pitch CD, its feedforward on the rate target's change (INAV's "
                "mc_cd_pitch, INAV units)"},
    ReadSetting{"fc.inav_pitch_d", T::Double, "23", 0, 2000, "",
                "fc.model = inav: pitch D (INAV's mc_d_pitch, INAV units)"},
    ReadSetting{"fc.inav_pitch_i", T::Double, "30", 0, 2000, "",
                "fc.model = inav: pitch I (INAV's mc_i_pitch, INAV units)"},
    ReadSetting{"fc.inav_pitch_p", T::Double, "40", 0, 2000, "",
                "fc.model = inav: pitch P (INAV's mc_p_pitch, INAV units)"},
    ReadSetting{"fc.inav_roll_cd", T::Double, "60", 0, 2000, "",
                "fc.model = inav: roll CD, its feedforward on the rate target's change (INAV's "
                "mc_cd_roll, INAV units)"},
    ReadSetting{"fc.inav_roll_d", T::Double, "23", 0, 2000, "",
                "fc.model = inav: roll D (INAV's mc_d_roll, INAV units)"},
    ReadSetting{"fc.inav_roll_i", T::Double, "30", 0, 2000, "",
                "fc.model = inav: roll I (INAV's mc_i_roll, INAV units)"},
    ReadSetting{"fc.inav_roll_p", T::Double, "40", 0, 2000, "",
                "fc.model = inav: roll P (INAV's mc_p_roll, INAV units)"},
    ReadSetting{"fc.inav_yaw_cd", T::Double, "60", 0, 2000, "",
                "fc.model = inav: yaw CD, its feedforward on the rate target's change (INAV's "
                "mc_cd_yaw, INAV units)"},
    ReadSetting{"fc.inav_yaw_d", T::Double, "0", 0, 2000, "",
                "fc.model = inav: yaw D (INAV's mc_d_yaw, INAV units)"},
    ReadSetting{"fc.inav_yaw_i", T::Double, "45", 0, 2000, "",
                "fc.model = inav: yaw I (INAV's mc_i_yaw, INAV units)"},
    ReadSetting{"fc.inav_yaw_p", T::Double, "85", 0, 2000, "",
                "fc.model = inav: yaw P (INAV's mc_p_yaw, INAV units)"},
    ReadSetting{"fc.mode", T::String, "angle", 0, 0, "", "angle (self-level) or acro"},
    ReadSetting{"fc.model", T::String, "auto", 0, 0, "",
                "whose FC the virtual FC flies: betaflight (2025.12), inav (INAV 9's level "
                "loop, stick curve and, with fc.inav_rate_loop, its rate loop), or auto: inav when "
                "the command's FC (--fc, train.fc, train.reflight_fc) is INAV SITL, else "
                "betaflight"},
    ReadSetting{"fc.pitch_d", T::Double, "34", 0, 500, "",
                "pitch D (Betaflight units; D-max's base)"},
    ReadSetting{"fc.pitch_d_max", T::Double, "46", 0, 500, "",
                "pitch D-max: D rises toward it on fast changes (0 or at most pitch_d: off)"},
    ReadSetting{"fc.pitch_f", T::Double, "125", 0, 2000, "", "pitch feedforward"},
    ReadSetting{"fc.pitch_i", T::Double, "84", 0, 500, "", "pitch I"},
    ReadSetting{"fc.pitch_p", T::Double, "47", 0, 500, "", "pitch P"},
    ReadSetting{"fc.rc_rate", T::Double, "7", 1, 25, "",
                "actual rates: centre sensitivity 10 * rc_rate deg/s"},
    ReadSetting{"fc.roll_d", T::Double, "30", 0, 500, "",
                "roll D (Betaflight units; D-max's base)"},
    ReadSetting{"fc.roll_d_max", T::Double, "40", 0, 500, "",
                "roll D-max: D rises toward it on fast changes (0 or at most roll_d: off)"},
    ReadSetting{"fc.roll_f", T::Double, "120", 0, 2000, "", "roll feedforward"},
    ReadSetting{"fc.roll_i", T::Double, "80", 0, 500, "", "roll I"},
    ReadSetting{"fc.roll_p", T::Double, "45", 0, 500, "",
                "roll P (Betaflight units; 45 is the 2025.12 default)"},
    ReadSetting{"fc.super_rate", T::Double, "67", 1, 200, "",
                "actual rates: maximum rate 10 * super_rate deg/s"},
    ReadSetting{"fc.yaw_d", T::Double, "0", 0, 500, "", "yaw D"},
    ReadSetting{"fc.yaw_f", T::Double, "120", 0, 2000, "", "yaw feedforward"},
    ReadSetting{"fc.yaw_i", T::Double, "80", 0, 500, "", "yaw I"},
    ReadSetting{"fc.yaw_p", T::Double, "45", 0, 500, "", "yaw P"},
    ReadSetting{"neat.activation", T::String, "steepened_sigmoid", 0, 0, "",
                "node function: steepened_sigmoid (1/(1+e^-4.9x)), sigmoid, gaussian, tanh, relu, "
                "identity"},
    ReadSetting{"neat.bias_input", T::Double, "1", -64, 64, "",
                "the bias input's value (the NEAT reference implementation: 1)"},
    ReadSetting{"neat.propagation", T::String, "synchronous", 0, 0, "",
                "in_order: each node reads the nodes before it at this step, only cycles read the "
                "last step; synchronous: every connection reads the last step (NEAT's reference "
                "implementation)"},
    ReadSetting{"pilot.acc_scale", T::Double, "0.05", 1e-6, 100, "1/(m/s^2)",
                "network input per m/s^2 of specific force: hover (9.81) gives 0.49"},
    ReadSetting{
        "pilot.extra_inputs", T::String, "", 0, 0, "",
        "comma list of inputs after the six IMU axes: target_body (3), velocity (3), "
        "velocity_body (3), target_integral_body (3, target_body integrated, m s), altitude (1)"},
    ReadSetting{"pilot.gyro_scale", T::Double, "0.2", 1e-6, 100, "1/(rad/s)",
                "network input per rad/s of body rate"},
    ReadSetting{"pilot.rc_max_us", T::Double, "2000", 1000, 2100, "us",
                "network output 1 maps here (the paper: 1900)"},
    ReadSetting{
        "pilot.rc_min_us", T::Double, "1000", 900, 2000, "us",
        "network output 0 maps here (the paper: 900); 1000..2000 puts output 0.5 at centre stick"},
    ReadSetting{"pilot.yaw", T::String, "network", 0, 0, "",
                "network: the network's fourth output is the yaw stick; centred: yaw stays centred "
                "and the FC holds the heading"},
    ReadSetting{"ports.probe_timeout_ms", T::Int, "300", 10, 5000, "ms",
                "how long `ports --probe` waits for each port to answer MSP_FC_VARIANT"},
    ReadSetting{"scenario.start_z_m", T::Double, "0", 0, 100, "m",
                "start height (0: resting on the ground)"},
    ReadSetting{"scenario.target_x_m", T::Double, "0", -1e4, 1e4, "m", "hover target, world east"},
    ReadSetting{"scenario.target_y_m", T::Double, "0", -1e4, 1e4, "m", "hover target, world north"},
    ReadSetting{"scenario.target_z_m", T::Double, "1.5", 0, 1e4, "m", "hover target, up"},
    ReadSetting{"sim.dt_s", T::Double, "0.001", 1e-5, 0.01, "s", "physics step"},
    ReadSetting{"sitl.binary", T::String, "", 0, 0, "",
                "a Betaflight or INAV SITL binary that --fc betaflight-sitl / inav-sitl starts in "
                "a fresh directory and stops at the end (empty: NEATPILOT_BETAFLIGHT_SITL or "
                "NEATPILOT_INAV_SITL, else fly a SITL you started)"},
    ReadSetting{"task.kind", T::String, "hover", 0, 0, "",
                "what an episode asks of the pilot: hover, waypoints or takeoff_land"},
    ReadSetting{"train.aggregate", T::String, "mean", 0, 0, "",
                "how a genome's episodes make one fitness: mean, min, or quantile"},
    ReadSetting{"train.checkpoint_every", T::Int, "1", 1, 100000, "generations",
                "write the population to checkpoint.json this often"},
    ReadSetting{"train.crown", T::String, "loopback", 0, 0, "",
                "how the champion is chosen: loopback (validation, else training fitness) or "
                "reflight (hybrid: the best bench fitness of the re-flown genomes)"},
    ReadSetting{"train.end_on_crash", T::Bool, "true", 0, 0, "",
                "end an episode at its first touchdown or boundary exit (the rest scores nothing)"},
    ReadSetting{"train.fc", T::String, "loopback", 0, 0, "",
                "FC backend the episodes fly against (loopback: in process, lockstep); a "
                "comma-separated list of FCs is a bench, one episode on each at a time"},
    ReadSetting{"train.generations", T::Int, "100", 1, 1000000, "generations",
                "generations to evolve (the quadcopter paper: 100)"},
    ReadSetting{"train.reflight_fc", T::String, "", 0, 0, "",
                "hybrid: FCs (a list as train.fc) that re-fly the best genomes of each "
                "loopback generation, logged in reflights.csv (empty: none)"},
    ReadSetting{"train.seed", T::Int, "1", 0, 2147483647, "",
                "decides the whole run: initial genomes, breeding and every episode's noise"},
    ReadSetting{"waypoints.course", T::String, "1.5 0 1.5; 1.5 1.5 2; 0 1.5 1.5; 0 0 1.5", 0, 0,
                "m", "waypoints: the course, 'x y z' per waypoint (world ENU), ';' between"},
};

std::vector<SettingSpec> assembleTable() {
  std::vector<SettingSpec> table;
  for (const auto& r : kReadSettings) {
    table.push_back(
        {r.key, r.type, std::string(r.default_value), r.min, r.max, r.unit, r.help, {}});
  }
  appendSimSettings(table);
  appendTrainingSettings(table);
  appendHoverSettings(table);
  appendWaypointSettings(table);
  appendTakeoffLandSettings(table);
  appendFcSettings(table);
  std::sort(table.begin(), table.end(),
            [](const SettingSpec& a, const SettingSpec& b) { return a.key < b.key; });
  const auto twice =
      std::adjacent_find(table.begin(), table.end(),
                         [](const SettingSpec& a, const SettingSpec& b) { return a.key == b.key; });
  if (twice != table.end()) {
    throw std::logic_error("setting '" + std::string(twice->key) + "' is declared twice");
  }
  return table;
}

}  // namespace

std::span<const SettingSpec> settingsTable() {
  static const std::vector<SettingSpec> table = assembleTable();
  return table;
}

}  // namespace host
