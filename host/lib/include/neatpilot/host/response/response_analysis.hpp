// An FC's answer to a stick programme, from the recorded input (the setpoint the sticks ask
// for) and output (the attitude or rate the quad reached): per step the delay, rise, overshoot
// and settling; from a chirp the gain and phase per band by cross-spectral estimate, with their
// coherence. Pure functions over uniformly sampled signals.
#pragma once

#include <span>
#include <vector>

namespace host {

struct StepMetrics {
  double delay_ms = 0;       // from the step to 10 % of the response's final value
  double rise_ms = 0;        // from 10 % to 90 %
  double overshoot_pct = 0;  // the peak beyond the final value, in percent of the step
  double settle_ms = 0;      // from the step until the response stays within 5 % of the step
};

/// `output` holds the response sampled every `dt_s` from the step on (sample 0 is the first
/// after the command changed), `before` the output's value just before the step. The final
/// value is the mean of the last fifth of the samples: the hold must be long enough to settle.
/// Throws std::invalid_argument for fewer than 10 samples or a response that never moved.
StepMetrics stepMetrics(std::span<const double> output, double before, double dt_s);

/// The mean of several steps' metrics.
StepMetrics meanStepMetrics(std::span<const StepMetrics> steps);

struct FrequencyPoint {
  double hz = 0;         // the band's centre
  double gain_db = 0;    // output amplitude over input amplitude
  double phase_deg = 0;  // output minus input; a lag is negative, unwrapped from the lowest band
  double coherence = 0;  // 0..1: how much of the output the input explains linearly
};

struct SpectralOptions {
  std::vector<double> bands_hz{0.3, 0.4, 0.5, 0.7, 1,  1.4, 2,
                               2.8, 4,   5,   7,   10, 14,  20};  // band centres, ascending
  double band_halfwidth = 0.03;  // a band: its centre +- this fraction, and at least +-1 bin
};

/// The transfer function from `input` to `output` (both sampled every `dt_s`) around each band
/// centre. The whole record is one untapered transform, its linear trend removed first: for a
/// chirp that sweeps beyond the bands on both sides, and a system whose memory is short against
/// the record, the output's spectrum is then the input's times the transfer function. Spectra
/// are summed over the band's bins; a band without input power is left out.
///
/// `reference` is the excitation when the input is not all of it: a chirp added to what a pilot
/// flying in closed loop asks. The estimate is then output over input as each correlates with
/// the reference (S_ry / S_rx), which the pilot's answer to noise does not bias, and the
/// coherence is the reference's with the output. Empty: the input is the excitation.
std::vector<FrequencyPoint> frequencyResponse(std::span<const double> input,
                                              std::span<const double> output, double dt_s,
                                              const SpectralOptions& options = {},
                                              std::span<const double> reference = {});

/// One record of a repeated excitation: input, output and (optional) reference, as above.
struct SpectralRecord {
  std::span<const double> input, output, reference;
};

/// The same estimate over several records (a chirp played again and again): each band's spectra
/// are summed over all of them, so that what the excitation does not explain (a real-time
/// path's jitter, the pilot's answers to noise) averages out of gain, phase and coherence.
std::vector<FrequencyPoint> frequencyResponse(std::span<const SpectralRecord> records, double dt_s,
                                              const SpectralOptions& options = {});

}  // namespace host
