#include "neatpilot/host/benchmarks/bench_msp.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <stdexcept>

#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/msp/messages.hpp"

namespace host {
namespace {

msp::SimulatorRequest sampleSimulatorRequest() {
  msp::SimulatorRequest s;
  s.flags = msp::sim_flag::kEnable | msp::sim_flag::kUseImu | msp::sim_flag::kExtBatteryVoltage |
            msp::sim_flag::kExtendedFlags;
  s.acc_millig = {12, -7, 1003};
  s.gyro_dps_x16 = {-40, 22, 5};
  s.attitude_decideg = {11, -4, 900};
  s.baro_pa = 101325;
  s.mag = {16000, 0, 0};
  s.vbat_decivolt = 168;
  return s;
}

// fastest of three passes, nanoseconds per iteration
double timePerIteration(std::uint64_t n, const std::function<std::uint64_t(std::uint64_t)>& body) {
  double best = 1e300;
  for (int pass = 0; pass < 3; ++pass) {
    const auto t0 = std::chrono::steady_clock::now();
    volatile std::uint64_t sink = body(n);
    (void)sink;
    const std::chrono::duration<double, std::nano> dt = std::chrono::steady_clock::now() - t0;
    best = std::min(best, dt.count() / static_cast<double>(n));
  }
  return best;
}

// bytes arrive from a transport in chunks: feed each frame as one chunk, `n` times, and hand
// each decoded frame to on_frame
template <class OnFrame>
void feedFrames(msp::Decoder& d, std::span<const std::uint8_t> frame, std::uint64_t n,
                OnFrame on_frame) {
  for (std::uint64_t i = 0; i < n; ++i) {
    std::size_t pos = 0;
    while (pos < frame.size()) {
      msp::DecodeEvent e;
      pos += d.feed(frame.subspan(pos), e);
      if (e == msp::DecodeEvent::Frame) on_frame(d.frame());
    }
  }
}

std::uint64_t feedFrames(msp::Decoder& d, std::span<const std::uint8_t> frame, std::uint64_t n) {
  std::uint64_t frames = 0;
  feedFrames(d, frame, n, [&](const msp::FrameView&) { ++frames; });
  return frames;
}

}  // namespace

MspBenchResult benchMsp(std::uint64_t frames) {
  MspBenchResult r;
  r.frames = frames;
  const auto request = sampleSimulatorRequest();
  std::array<std::uint8_t, 64> payload{};
  std::array<std::uint8_t, 96> frame{};
  const msp::FrameHeader header{msp::Version::V2, msp::Direction::Request, msp::id::kInavSimulator,
                                0};

  r.simulator_encode_ns = timePerIteration(frames, [&](std::uint64_t n) {
    std::uint64_t bytes = 0;
    for (std::uint64_t i = 0; i < n; ++i) {
      msp::SimulatorRequest s = request;
      s.acc_millig[0] = static_cast<std::int16_t>(i);  // defeat hoisting
      msp::Writer w(payload);
      s.encode(w);
      bytes += msp::encodeFrame(header, w.written(), frame).value_or(0);
    }
    return bytes;
  });

  msp::Writer w(payload);
  request.encode(w);
  const auto len = msp::encodeFrame(header, w.written(), frame).value();
  const std::span<const std::uint8_t> sim_frame(frame.data(), len);
  msp::Decoder decoder;
  r.simulator_decode_ns =
      timePerIteration(frames, [&](std::uint64_t n) { return feedFrames(decoder, sim_frame, n); });
  if (decoder.stats().frames != 3 * frames) throw std::logic_error("bench: decoder lost frames");

  // the figure that matters on the hot path: bytes in, typed message out
  r.simulator_full_decode_ns = timePerIteration(frames, [&](std::uint64_t n) {
    std::uint64_t sum = 0;
    feedFrames(decoder, sim_frame, n, [&](const msp::FrameView& f) {
      sum += msp::SimulatorRequest::decode(f.payload)->baro_pa;
    });
    return sum;
  });

  msp::SetRawRc rc;
  rc.count = 8;
  rc.channel_us = {1500, 1500, 1000, 1500, 1900, 1000, 1000, 1000};
  msp::Writer rw(payload);
  rc.encode(rw);
  const auto rc_len =
      msp::encodeFrame({msp::Version::V1, msp::Direction::Request, msp::id::kSetRawRc, 0},
                       rw.written(), frame)
          .value();
  const std::span<const std::uint8_t> rc_frame(frame.data(), rc_len);
  r.set_raw_rc_decode_ns =
      timePerIteration(frames, [&](std::uint64_t n) { return feedFrames(decoder, rc_frame, n); });
  return r;
}

nlohmann::json toJson(const MspBenchResult& r) {
  return {{"msp_simulator_encode_ns", r.simulator_encode_ns},
          {"msp_encode_frames_per_s", 1e9 / r.simulator_encode_ns},
          {"msp_frame_decode_ns", r.simulator_decode_ns},
          {"msp_decode_ns", r.simulator_full_decode_ns},
          {"msp_decode_frames_per_s", 1e9 / r.simulator_full_decode_ns},
          {"msp_set_raw_rc_decode_ns", r.set_raw_rc_decode_ns},
          {"msp_bench_frames", r.frames}};
}

}  // namespace host
