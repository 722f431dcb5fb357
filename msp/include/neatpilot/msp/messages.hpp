// Typed MSP messages: one value struct per message, each with encode() and decode().
//
// decode() takes a payload and returns nullopt when it is too short for the fields that must be
// there; bytes after the known fields are ignored so newer firmware still decodes. Fields keep
// the firmware's integer units (named in each field); SI conversion happens in hil/.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "neatpilot/msp/framing/reader_writer.hpp"
#include "neatpilot/msp/ids.hpp"

namespace msp {

using Payload = std::span<const std::uint8_t>;

struct ApiVersion {
  static constexpr std::uint16_t kId = id::kApiVersion;
  std::uint8_t protocol = 0;
  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  void encode(Writer& w) const;
  static std::optional<ApiVersion> decode(Payload p);
};

struct FcVariant {
  static constexpr std::uint16_t kId = id::kFcVariant;
  std::string code;  // four letters: "BTFL", "INAV", ...
  void encode(Writer& w) const;
  static std::optional<FcVariant> decode(Payload p);
};

/// Classic form: major.minor.patch. Betaflight calendar form (2025.12 on): major = year - 2000,
/// minor = month, patch, then a length-prefixed label such as "2026.12.0-alpha".
struct FcVersion {
  static constexpr std::uint16_t kId = id::kFcVersion;
  std::uint8_t major = 0;
  std::uint8_t minor = 0;
  std::uint8_t patch = 0;
  std::string label;  // empty in the classic form
  bool isCalendarVersion() const { return !label.empty() || major >= 20; }
  std::string toString() const;
  void encode(Writer& w) const;
  static std::optional<FcVersion> decode(Payload p);
};

struct BoardInfo {
  static constexpr std::uint16_t kId = id::kBoardInfo;
  std::string board_id;  // four letters
  std::uint16_t hardware_revision = 0;
  std::uint8_t osd_support = 0;   // 0 none, 2 MAX7456
  std::uint8_t capabilities = 0;  // bit0 VCP, bit1 soft serial, bit3 flash bootloader, bit6 RX bind
  std::string target_name;
  // Betaflight adds these (API 1.42..1.44); INAV stops after the target name.
  bool has_details = false;
  std::string board_name;
  std::string manufacturer_id;
  std::array<std::uint8_t, 32> signature{};
  std::uint8_t mcu_type = 0;
  std::uint8_t configuration_state = 0;
  std::uint16_t gyro_rate_hz = 0;
  std::uint32_t configuration_problems = 0;  // bit0 acc needs calibration, bit1 motor protocol off
  void encode(Writer& w) const;
  static std::optional<BoardInfo> decode(Payload p);
};

struct BuildInfo {
  static constexpr std::uint16_t kId = id::kBuildInfo;
  std::string date;          // "Dec 13 2026"
  std::string time;          // "07:21:22"
  std::string git_revision;  // seven characters
  void encode(Writer& w) const;
  static std::optional<BuildInfo> decode(Payload p);
};

/// MSP_STATUS and MSP_STATUS_EX share a layout; they differ in bytes 13..14. INAV sends only the
/// first 11 bytes of MSP_STATUS (has_arming_flags false) and a truncated STATUS_EX: use
/// InavStatus for INAV's arming flags.
struct StatusFields {
  std::uint16_t cycle_time_us = 0;
  std::uint16_t i2c_errors = 0;
  std::uint16_t sensors = 0;     // bit per sensor, see sensorNames()
  std::uint32_t mode_flags = 0;  // bit n = n-th entry of MSP_BOXIDS active
  std::uint8_t pid_profile = 0;
  bool has_arming_flags = false;
  std::uint16_t cpu_load_percent = 0;
  std::uint8_t pid_profile_count = 0;  // STATUS_EX only
  std::uint8_t rate_profile = 0;       // STATUS_EX only
  std::uint8_t extra_mode_byte_count = 0;
  std::array<std::uint8_t, 15> extra_mode_flags{};
  std::uint8_t arming_disable_flag_count = 0;
  std::uint32_t arming_disable_flags = 0;
  std::uint8_t config_state = 0;  // bit0 reboot required
  std::uint16_t cpu_temp_c = 0;
  std::uint8_t rate_profile_count = 0;
  std::uint8_t battery_profile_count = 0;
  std::uint8_t battery_profile = 0;
};

struct Status : StatusFields {
  static constexpr std::uint16_t kId = id::kStatus;
  void encode(Writer& w) const;
  static std::optional<Status> decode(Payload p);
};

struct StatusEx : StatusFields {
  static constexpr std::uint16_t kId = id::kStatusEx;
  void encode(Writer& w) const;
  static std::optional<StatusEx> decode(Payload p);
};

/// MSP2_INAV_STATUS: INAV's status with the full 32-bit arming flags.
struct InavStatus {
  static constexpr std::uint16_t kId = id::kInavStatus;
  std::uint16_t cycle_time_us = 0;
  std::uint16_t i2c_errors = 0;
  std::uint16_t sensors = 0;
  std::uint16_t cpu_load_percent = 0;
  std::uint8_t profiles = 0;  // battery profile << 4 | config profile
  std::uint32_t arming_flags = 0;
  std::vector<std::uint8_t> box_mode_bytes;  // active boxes, little-endian bitmask
  void encode(Writer& w) const;
  static std::optional<InavStatus> decode(Payload p);
};

/// Raw sensor values in firmware units. Betaflight >= 4.5: acc LSB (1 g = acc_1G, 2048 on 16 g
/// parts), gyro LSB (deg/s = v / 16.384). INAV: acc 1 g = 512, gyro whole deg/s.
struct RawImu {
  static constexpr std::uint16_t kId = id::kRawImu;
  std::array<std::int16_t, 3> acc{};
  std::array<std::int16_t, 3> gyro{};
  std::array<std::int16_t, 3> mag{};
  void encode(Writer& w) const;
  static std::optional<RawImu> decode(Payload p);
};

/// Motor outputs, Betaflight 1000..2000 (1000 stopped, 0 disabled); INAV raw motor values.
struct Motor {
  static constexpr std::uint16_t kId = id::kMotor;
  static constexpr std::size_t kMaxMotors = 8;
  std::array<std::uint16_t, kMaxMotors> value{};
  std::uint8_t count = 0;
  void encode(Writer& w) const;
  static std::optional<Motor> decode(Payload p);
};

/// Channel values in microseconds, internal order: roll, pitch, yaw, throttle, AUX1...
struct Rc {
  static constexpr std::uint16_t kId = id::kRc;
  static constexpr std::size_t kMaxChannels = 32;
  std::array<std::uint16_t, kMaxChannels> channel_us{};
  std::uint8_t count = 0;
  void encode(Writer& w) const;
  static std::optional<Rc> decode(Payload p);
};

struct Attitude {
  static constexpr std::uint16_t kId = id::kAttitude;
  std::int16_t roll_decideg = 0;
  std::int16_t pitch_decideg = 0;
  std::int16_t yaw_deg = 0;  // whole degrees, 0..359
  void encode(Writer& w) const;
  static std::optional<Attitude> decode(Payload p);
};

struct Altitude {
  static constexpr std::uint16_t kId = id::kAltitude;
  std::int32_t altitude_cm = 0;
  std::int16_t vario_cmps = 0;
  bool has_baro_altitude = false;  // INAV only
  std::int32_t baro_altitude_cm = 0;
  void encode(Writer& w) const;
  static std::optional<Altitude> decode(Payload p);
};

/// rcmap[function] = raw channel position carrying it (function order R, P, Y, T, AUX1..).
struct RxMap {
  static constexpr std::uint16_t kId = id::kRxMap;
  static constexpr std::size_t kMaxEntries = 8;
  std::array<std::uint8_t, kMaxEntries> map{};
  std::uint8_t count = 0;
  void encode(Writer& w) const;
  static std::optional<RxMap> decode(Payload p);
};

/// Permanent box ids in active-box order; bit n of the status mode flags is entry n.
struct BoxIds {
  static constexpr std::uint16_t kId = id::kBoxIds;
  std::vector<std::uint8_t> ids;
  void encode(Writer& w) const;
  static std::optional<BoxIds> decode(Payload p);
};

/// Box names in active-box order (a ';'-separated list; Betaflight sends it as a jumbo reply).
struct BoxNames {
  static constexpr std::uint16_t kId = id::kBoxNames;
  std::vector<std::string> names;
  void encode(Writer& w) const;
  static std::optional<BoxNames> decode(Payload p);
};

/// Steps are 25 us wide from 900 us: step = (us - 900) / 25, 0..48.
std::uint8_t modeRangeStepFromUs(int us);
int modeRangeUsFromStep(std::uint8_t step);

struct ModeRange {
  std::uint8_t permanent_id = 0;
  std::uint8_t aux_index = 0;  // 0 = AUX1 (the fifth channel)
  std::uint8_t start_step = 0;
  std::uint8_t end_step = 0;
  bool enabled() const { return start_step < end_step; }
};

/// One motor's share of throttle, roll, pitch and yaw in INAV's custom mixer (each -2..2; a
/// throttle of 0 ends the list: INAV counts its motors up to the first such rule).
struct MotorMixRule {
  double throttle = 0, roll = 0, pitch = 0, yaw = 0;
  bool operator==(const MotorMixRule&) const = default;
};

/// MSP2_COMMON_MOTOR_MIXER: the rules of every motor slot (INAV sends a second profile's after
/// the first; only the first is kept).
struct MotorMixer {
  static constexpr std::uint16_t kId = id::kCommonMotorMixer;
  static constexpr std::size_t kMaxRules = 16;
  std::vector<MotorMixRule> rules;
  /// Motors INAV mixes: the rules before the first with throttle 0.
  std::size_t motorCount() const;
  void encode(Writer& w) const;
  static std::optional<MotorMixer> decode(Payload p);
};

/// MSP2_COMMON_SET_MOTOR_MIXER: one motor's rule.
struct SetMotorMixer {
  static constexpr std::uint16_t kId = id::kCommonSetMotorMixer;
  std::uint8_t index = 0;
  MotorMixRule rule;
  void encode(Writer& w) const;
  static std::optional<SetMotorMixer> decode(Payload p);
};

/// MSP2_INAV_MIXER: the platform the mixer drives, among other things.
struct InavMixer {
  static constexpr std::uint16_t kId = id::kInavMixer;
  static constexpr std::uint8_t kPlatformMultirotor = 0;
  std::uint8_t motor_direction_inverted = 0;
  std::uint8_t motor_stop_on_low = 0;
  std::uint8_t platform_type = kPlatformMultirotor;
  std::uint8_t has_flaps = 0;
  std::uint16_t applied_preset = 0;
  std::uint8_t max_motors = 0, max_servos = 0;
  void encode(Writer& w) const;
  static std::optional<InavMixer> decode(Payload p);
};

/// The enabled features, a bit each (INAV's and Betaflight's numbering).
struct FeatureConfig {
  static constexpr std::uint16_t kId = id::kFeatureConfig;
  static constexpr std::uint32_t kGps = 1u << 7;
  std::uint32_t mask = 0;
  void encode(Writer& w) const;
  static std::optional<FeatureConfig> decode(Payload p);
};

struct SetFeatureConfig {
  static constexpr std::uint16_t kId = id::kSetFeatureConfig;
  FeatureConfig features;
  void encode(Writer& w) const { features.encode(w); }
};

struct SetInavMixer {
  static constexpr std::uint16_t kId = id::kInavSetMixer;
  InavMixer mixer;
  void encode(Writer& w) const { mixer.encode(w); }
};

struct ModeRanges {
  static constexpr std::uint16_t kId = id::kModeRanges;
  std::vector<ModeRange> ranges;  // one per slot
  void encode(Writer& w) const;
  static std::optional<ModeRanges> decode(Payload p);
};

struct SetModeRange {
  static constexpr std::uint16_t kId = id::kSetModeRange;
  std::uint8_t slot = 0;
  ModeRange range;
  bool has_link = false;  // Betaflight's optional mode logic and linked mode
  std::uint8_t mode_logic = 0;
  std::uint8_t linked_to = 0;
  void encode(Writer& w) const;
  static std::optional<SetModeRange> decode(Payload p);
};

/// Channel values in microseconds, raw transmitter order (AETR by default: roll, pitch,
/// throttle, yaw, AUX1..). Channels not sent are set to 0 by the FC, which counts as invalid.
struct SetRawRc {
  static constexpr std::uint16_t kId = id::kSetRawRc;
  static constexpr std::size_t kMaxChannels = 18;  // MAX_SUPPORTED_RC_CHANNEL_COUNT
  std::array<std::uint16_t, kMaxChannels> channel_us{};
  std::uint8_t count = 0;
  void encode(Writer& w) const;
  static std::optional<SetRawRc> decode(Payload p);
};

/// Motor test values (only effective while disarmed), Betaflight 1000..2000.
struct SetMotor {
  static constexpr std::uint16_t kId = id::kSetMotor;
  std::array<std::uint16_t, 8> value{};
  void encode(Writer& w) const;
  static std::optional<SetMotor> decode(Payload p);
};

/// Request and reply share the layout: an optional mode (0 firmware, 1 ROM bootloader, 2 MSC,
/// 3 MSC UTC, 4 flash bootloader).
struct Reboot {
  static constexpr std::uint16_t kId = id::kReboot;
  bool has_mode = false;
  std::uint8_t mode = 0;
  void encode(Writer& w) const;
  static std::optional<Reboot> decode(Payload p);
};

struct SetArmingDisabled {
  static constexpr std::uint16_t kId = id::kSetArmingDisabled;
  bool disable = true;
  bool has_runaway_takeoff = false;
  bool runaway_takeoff_disable = false;
  void encode(Writer& w) const;
  static std::optional<SetArmingDisabled> decode(Payload p);
};

/// INAV's settings by name: the request is the name with a terminating NUL; the reply is the
/// value's raw bytes (one byte for enums such as receiver_type).
struct CommonSetting {
  static constexpr std::uint16_t kId = id::kCommonSetting;
  std::string name;
  void encode(Writer& w) const;
  static std::optional<CommonSetting> decode(Payload p);
};

struct SetCommonSetting {
  static constexpr std::uint16_t kId = id::kCommonSetSetting;
  std::string name;
  std::vector<std::uint8_t> value;  // raw bytes, as the setting's type lays them out
  void encode(Writer& w) const;
  static std::optional<SetCommonSetting> decode(Payload p);
};

/// INAV's receiver_type values.
inline constexpr std::uint8_t kInavReceiverSerial = 1;
inline constexpr std::uint8_t kInavReceiverMsp = 2;

/// INAV HITL (MSP_SIMULATOR, MSP v2 0x201F), request format version 2.
namespace sim_flag {
inline constexpr std::uint16_t kEnable = 1 << 0;
inline constexpr std::uint16_t kSimulateBattery = 1 << 1;
inline constexpr std::uint16_t kMuteBeeper = 1 << 2;
inline constexpr std::uint16_t kUseImu = 1 << 3;  // the FC's AHRS integrates our acc and gyro
inline constexpr std::uint16_t kHasNewGpsData = 1 << 4;
inline constexpr std::uint16_t kExtBatteryVoltage = 1 << 5;
inline constexpr std::uint16_t kAirspeed = 1 << 6;
inline constexpr std::uint16_t kExtendedFlags = 1 << 7;  // a second flag byte ends the payload
inline constexpr std::uint16_t kGpsTimeout = 1 << 8;
inline constexpr std::uint16_t kPitotFailure = 1 << 9;
}  // namespace sim_flag

struct SimulatorRequest {
  static constexpr std::uint16_t kId = id::kInavSimulator;
  static constexpr std::uint8_t kFormatVersion = 2;
  static constexpr std::size_t kFullSize = 58;
  static constexpr std::size_t kMinSensorPayload = 14;  // shorter payloads only toggle HITL

  std::uint16_t flags = 0;        // sim_flag bits; the high byte travels only with kExtendedFlags
  bool has_sensor_data = true;    // false: a 2-byte enable/disable request
  std::uint8_t gps_fix_type = 0;  // 0 none, 2 3D
  std::uint8_t gps_num_sat = 0;
  std::int32_t gps_lat_e7 = 0;  // deg * 1e7
  std::int32_t gps_lon_e7 = 0;
  std::int32_t gps_alt_cm = 0;
  std::int16_t gps_ground_speed_cmps = 0;
  std::int16_t gps_ground_course_decideg = 0;  // 0..3600
  std::array<std::int16_t, 3> gps_vel_ned_cmps{};
  std::array<std::int16_t, 3> attitude_decideg{};  // roll right-down +, pitch nose-down +, yaw CW
  std::array<std::int16_t, 3> acc_millig{};        // level: (0, 0, +1000)
  std::array<std::int16_t, 3> gyro_dps_x16{};      // deg/s * 16
  std::uint32_t baro_pa = 0;
  std::array<std::int16_t, 3> mag{};  // all zero reads as a failed compass
  std::uint8_t vbat_decivolt = 0;     // with kExtBatteryVoltage
  std::uint16_t airspeed_cmps = 0;    // with kAirspeed

  /// A request that only enables (or leaves) HITL: `02 01` / `02 00`.
  static SimulatorRequest toggle(bool enable);
  void encode(Writer& w) const;
  static std::optional<SimulatorRequest> decode(Payload p);
};

struct SimulatorReply {
  static constexpr std::uint16_t kId = id::kInavSimulator;
  static constexpr std::uint8_t kStatusArmed = 1 << 6;
  static constexpr std::uint8_t kStatusAirplane = 1 << 7;
  std::array<std::int16_t, 4> stabilized{};  // mixer inputs roll, pitch, yaw, throttle, -500..500
  std::uint8_t status = 0;                   // bits 0-2 debug index, bit 6 armed, bit 7 airplane
  std::int32_t debug_value = 0;
  std::array<std::int16_t, 3> attitude_decideg{};  // roll, pitch, yaw 0..3600
  std::size_t osd_bytes = 0;                       // OSD data after the fixed part (not kept)
  bool armed() const { return (status & kStatusArmed) != 0; }
  void encode(Writer& w) const;
  static std::optional<SimulatorReply> decode(Payload p);
};

}  // namespace msp
