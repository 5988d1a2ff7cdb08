#pragma once
// The power spectral density of a uniformly sampled signal for the report's spectra of the EE
// error (docs/report-command.md): Welch's estimate with Hann-windowed segments (one segment: the
// plain Hann periodogram). A direct DFT evaluated only at the bins below a frequency cap, which for
// the report's sizes (≤ a few thousand samples per segment, ≤ a few hundred bins) is cheaper than
// padding to an FFT size and keeps the bins at the segment's own resolution fs / n.
#include <vector>

namespace cdpm {

struct PowerSpectrum {
  std::vector<double> frequency_hz;  // bins k·fs/n, k = 0, 1, ... up to the cap [Hz]
  std::vector<double> density;       // one-sided PSD at each bin [unit²/Hz]
  int segments = 0;                  // segments averaged
  double resolution_hz = 0.0;        // fs / n: the bin spacing [Hz]
};

// Welch's one-sided PSD of x (sampled at `sample_rate_hz`): segments of `segment_length` samples
// (0 or more than x.size(): one segment of all of x) overlapping by half, the segment's mean
// removed, a Hann window w_j = sin²(π j / n), P_k = c |Σ_j w_j x_j e^{−2πi jk/n}|² / (fs Σ_j w_j²)
// with c = 2 except at k = 0 and k = n/2 (c = 1), averaged over the segments. So Σ_k P_k · fs/n is
// the mean-removed signal's variance (Parseval, up to the window's leakage), and a sine of
// amplitude A at a bin frequency gives a peak whose area Σ P_k fs/n over its window lobe is A²/2.
// Bins above `max_frequency_hz` (and above fs/2) are not computed. Throws InputError for a rate
// that is not positive and finite, fewer than 4 samples per segment, or a non-finite sample.
PowerSpectrum WelchPsd(const std::vector<double>& x, double sample_rate_hz, int segment_length = 0,
                       double max_frequency_hz = 1e300);

}  // namespace cdpm
