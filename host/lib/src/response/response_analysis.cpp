#include "neatpilot/host/response/response_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace host {
namespace {

// the time at which samples a (at index i) and b (at i + 1) cross `level`, linearly
double crossing(double a, double b, std::size_t i, double level, double dt_s) {
  const double f = b == a ? 0.0 : (level - a) / (b - a);
  return (static_cast<double>(i) + std::clamp(f, 0.0, 1.0)) * dt_s;
}

// the first time the normalised response reaches `level`
double firstReach(std::span<const double> r, double level, double dt_s) {
  if (r[0] >= level) return 0;
  for (std::size_t i = 0; i + 1 < r.size(); ++i) {
    if (r[i + 1] >= level) return crossing(r[i], r[i + 1], i, level, dt_s);
  }
  return static_cast<double>(r.size()) * dt_s;
}

double settleTime(std::span<const double> r, double band, double dt_s) {
  for (std::size_t i = r.size(); i-- > 0;) {
    const double off = std::abs(r[i] - 1.0);
    if (off <= band) continue;
    if (i + 1 == r.size()) return static_cast<double>(r.size()) * dt_s;
    // between the last sample outside and the first inside for good
    return crossing(off, std::abs(r[i + 1] - 1.0), i, band, dt_s);
  }
  return 0;
}

// the samples less their least-squares line, so that a slow drift leaks into no band
std::vector<double> detrended(std::span<const double> v) {
  const auto n = static_cast<double>(v.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const auto t = static_cast<double>(i);
    sx += t;
    sy += v[i];
    sxx += t * t;
    sxy += t * v[i];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double offset = (sy - slope * sx) / n;
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    out[i] = v[i] - offset - slope * static_cast<double>(i);
  return out;
}

// one bin of the record's discrete Fourier transform, by a rotating phasor (the bins of
// interest are few against the record's length)
std::complex<double> dftBin(const std::vector<double>& v, double bin) {
  const double w = -2 * std::numbers::pi * bin / static_cast<double>(v.size());
  const std::complex<double> turn(std::cos(w), std::sin(w));
  std::complex<double> phasor(1, 0), sum(0, 0);
  for (std::size_t i = 0; i < v.size(); ++i) {
    sum += v[i] * phasor;
    phasor *= turn;
    // set afresh now and then: a long record's products drift off the unit circle
    if ((i & 1023) == 1023) phasor = std::polar(1.0, w * static_cast<double>(i + 1));
  }
  return sum;
}

// over a band's bins: the reference's cross spectra with the input and the output, and the
// reference's and the output's power
struct BandSums {
  std::complex<double> reference_input{};
  std::complex<double> cross{};
  double input = 0;
  double output = 0;
};

// one record with its linear trends removed, the reference being the input when none is given
struct DetrendedRecord {
  std::vector<double> input, output, reference;
  bool reference_is_input = false;  // then `reference` stays empty
  double resolution_hz = 0;
};

DetrendedRecord detrendedRecord(const SpectralRecord& rec, double dt_s) {
  if (rec.input.size() != rec.output.size() ||
      (!rec.reference.empty() && rec.reference.size() != rec.input.size())) {
    throw std::invalid_argument("input, output and reference differ in length");
  }
  if (rec.input.size() < 16) throw std::invalid_argument("too few samples for a spectrum");
  DetrendedRecord d;
  d.input = detrended(rec.input);
  d.output = detrended(rec.output);
  d.reference_is_input = rec.reference.empty();
  if (!d.reference_is_input) d.reference = detrended(rec.reference);
  d.resolution_hz = 1.0 / (static_cast<double>(rec.input.size()) * dt_s);
  return d;
}

// a band's bins of one record added to its sums: its centre +- halfwidth, at least +-1 bin
void addBand(BandSums& sums, const DetrendedRecord& rec, double centre, double halfwidth) {
  const double nearest = std::round(centre / rec.resolution_hz);
  const auto first = static_cast<long>(
      std::min(nearest - 1, std::ceil(centre * (1 - halfwidth) / rec.resolution_hz)));
  const auto last = static_cast<long>(
      std::max(nearest + 1, std::floor(centre * (1 + halfwidth) / rec.resolution_hz)));
  for (long bin = std::max(1L, first); bin <= last; ++bin) {
    const auto fx = dftBin(rec.input, static_cast<double>(bin));
    const auto fy = dftBin(rec.output, static_cast<double>(bin));
    const auto fr = rec.reference_is_input ? fx : dftBin(rec.reference, static_cast<double>(bin));
    sums.reference_input += std::conj(fr) * fx;
    sums.cross += std::conj(fr) * fy;
    sums.input += std::norm(fr);
    sums.output += std::norm(fy);
  }
}

}  // namespace

StepMetrics stepMetrics(std::span<const double> output, double before, double dt_s) {
  if (output.size() < 10) throw std::invalid_argument("a step needs at least 10 samples");
  const std::size_t tail = std::max<std::size_t>(1, output.size() / 5);
  double final_value = 0;
  for (std::size_t i = output.size() - tail; i < output.size(); ++i) final_value += output[i];
  final_value /= static_cast<double>(tail);
  const double step = final_value - before;
  if (!(std::abs(step) > 1e-12)) throw std::invalid_argument("the response never moved");
  std::vector<double> r(output.size());
  for (std::size_t i = 0; i < r.size(); ++i) r[i] = (output[i] - before) / step;
  StepMetrics m;
  const double t10 = firstReach(r, 0.1, dt_s);
  const double t90 = firstReach(r, 0.9, dt_s);
  m.delay_ms = t10 * 1000;
  m.rise_ms = (t90 - t10) * 1000;
  m.overshoot_pct = std::max(0.0, *std::max_element(r.begin(), r.end()) - 1.0) * 100;
  m.settle_ms = settleTime(r, 0.05, dt_s) * 1000;
  return m;
}

StepMetrics meanStepMetrics(std::span<const StepMetrics> steps) {
  StepMetrics m;
  if (steps.empty()) return m;
  for (const auto& s : steps) {
    m.delay_ms += s.delay_ms;
    m.rise_ms += s.rise_ms;
    m.overshoot_pct += s.overshoot_pct;
    m.settle_ms += s.settle_ms;
  }
  const auto n = static_cast<double>(steps.size());
  m.delay_ms /= n;
  m.rise_ms /= n;
  m.overshoot_pct /= n;
  m.settle_ms /= n;
  return m;
}

std::vector<FrequencyPoint> frequencyResponse(std::span<const double> input,
                                              std::span<const double> output, double dt_s,
                                              const SpectralOptions& options,
                                              std::span<const double> reference) {
  const SpectralRecord record{input, output, reference};
  return frequencyResponse(std::span<const SpectralRecord>(&record, 1), dt_s, options);
}

std::vector<FrequencyPoint> frequencyResponse(std::span<const SpectralRecord> records, double dt_s,
                                              const SpectralOptions& options) {
  if (records.empty()) throw std::invalid_argument("no record for a spectrum");
  const auto& centres = options.bands_hz;
  if (!std::is_sorted(centres.begin(), centres.end())) {
    throw std::invalid_argument("band centres must be given in ascending order");
  }
  std::vector<DetrendedRecord> detrended_records;
  detrended_records.reserve(records.size());
  for (const auto& rec : records) detrended_records.push_back(detrendedRecord(rec, dt_s));
  std::vector<FrequencyPoint> out;
  double unwrap = 0, last_phase = 0;
  for (const double centre : centres) {
    BandSums sums;
    for (const auto& rec : detrended_records) addBand(sums, rec, centre, options.band_halfwidth);
    if (!(sums.input > 0) || !(sums.output > 0) || std::abs(sums.reference_input) == 0) continue;
    FrequencyPoint p;
    p.hz = centre;
    const auto h = sums.cross / sums.reference_input;
    p.gain_db = 20 * std::log10(std::abs(h));
    const double phase = std::arg(h) * 180 / std::numbers::pi;
    if (!out.empty()) {
      while (phase + unwrap - last_phase > 180) unwrap -= 360;
      while (phase + unwrap - last_phase < -180) unwrap += 360;
    }
    p.phase_deg = phase + unwrap;
    last_phase = p.phase_deg;
    p.coherence = std::norm(sums.cross) / (sums.input * sums.output);
    out.push_back(p);
  }
  return out;
}

}  // namespace host
