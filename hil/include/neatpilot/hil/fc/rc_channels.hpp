// What neatpilot's RC channels mean to every FC it flies: the AUX1 range that arms, and the
// frame that leaves an FC safe.
#pragma once

#include <array>
#include <cstdint>

namespace hil {

/// AUX1 range that arms (and selects angle mode): neatpilot sends 2000 us to arm, 1000 us not.
inline constexpr int kArmRangeMinUs = 1700, kArmRangeMaxUs = 2100;

/// The RC frame that leaves an FC safe, in transmitter order (AETR, then AUX1..AUX4): sticks
/// centred, throttle and every AUX low. Every exit path sends it before leaving HITL.
inline constexpr std::array<std::uint16_t, 8> kSafeRcFrameUs{1500, 1500, 1000, 1500,
                                                             1000, 1000, 1000, 1000};

}  // namespace hil
