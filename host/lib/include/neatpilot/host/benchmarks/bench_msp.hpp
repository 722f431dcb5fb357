// MSP codec throughput, the first figures of `neatpilot bench`.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

namespace host {

struct MspBenchResult {
  double simulator_encode_ns = 0;       // build the 58-byte MSP_SIMULATOR payload and its v2 frame
  double simulator_decode_ns = 0;       // feed that 67-byte frame through the decoder
  double simulator_full_decode_ns = 0;  // the same, plus the typed SimulatorRequest::decode
  double set_raw_rc_decode_ns = 0;      // a v1 MSP_SET_RAW_RC frame (8 channels)
  std::uint64_t frames = 0;
};

/// Runs each measurement `frames` times, three passes, and keeps the fastest pass.
MspBenchResult benchMsp(std::uint64_t frames);

nlohmann::json toJson(const MspBenchResult& r);

}  // namespace host
