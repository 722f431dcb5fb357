// The byte encodings of a Betaflight blackbox log's frames: variable-byte integers (zig-zag for
// signed ones), the packed groups Betaflight uses for P-frames and the 14-bit negated battery
// field. Appends to a byte buffer; nothing here allocates once the buffer has grown.
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace hil::blackbox {

/// Field encodings as a log's header numbers them.
enum class Encoding : int {
  SignedVb = 0,
  UnsignedVb = 1,
  Neg14Bit = 3,
  Tag8_8Svb = 6,
  Tag2_3S32 = 7,
  Tag8_4S16 = 8,
  Null = 9,
};

/// Field predictors as a log's header numbers them.
enum class Predictor : int {
  Zero = 0,
  Previous = 1,
  StraightLine = 2,
  Average2 = 3,
  MinThrottle = 4,
  Motor0 = 5,
  Increment = 6,
  VbatRef = 9,
  MinMotor = 11,
};

void writeUnsignedVb(std::string& out, std::uint32_t value);
void writeSignedVb(std::string& out, std::int32_t value);
/// The low 14 bits of -value, as an unsigned variable-byte integer.
void writeNeg14Bit(std::string& out, std::int32_t value);
/// Up to 8 values: a byte of which are non-zero, then those as signed variable-byte integers;
/// a single value is written alone, without the byte.
void writeTag8_8Svb(std::string& out, std::span<const std::int32_t> values);
/// Three values in 2, 4, 6 bits each or in 8 to 32 bits each, after a selector.
void writeTag2_3S32(std::string& out, std::span<const std::int32_t, 3> values);
/// Four values of 0, 4, 8 or 16 bits each (clamped to 16 bits), after a selector byte; nibbles
/// packed high first.
void writeTag8_4S16(std::string& out, std::span<const std::int32_t, 4> values);

}  // namespace hil::blackbox
