#include "cdpm/design/power_spectrum.h"

#include <cmath>
#include <complex>
#include <string>

#include "cdpm/runtime/input_error.h"

namespace cdpm {

PowerSpectrum WelchPsd(const std::vector<double>& x, double sample_rate_hz, int segment_length,
                       double max_frequency_hz) {
  if (!(sample_rate_hz > 0.0) || !std::isfinite(sample_rate_hz)) {
    throw InputError("power spectrum: sample rate " + std::to_string(sample_rate_hz) + " Hz: must be > 0 and finite");
  }
  const int size = static_cast<int>(x.size());
  const int n = segment_length <= 0 || segment_length > size ? size : segment_length;
  if (n < 4) throw InputError("power spectrum: " + std::to_string(n) + " samples per segment: needs at least 4");
  for (double v : x) {
    if (!std::isfinite(v)) throw InputError("power spectrum: a sample is not finite");
  }
  PowerSpectrum out;
  out.resolution_hz = sample_rate_hz / n;
  const int nyquist = n / 2;
  int bins = nyquist + 1;
  if (max_frequency_hz < sample_rate_hz / 2) {
    bins = std::min(bins, static_cast<int>(std::floor(max_frequency_hz / out.resolution_hz)) + 1);
  }
  bins = std::max(bins, 1);
  std::vector<double> window(n);
  double window_energy = 0.0;
  for (int j = 0; j < n; ++j) {
    const double s = std::sin(M_PI * j / n);
    window[j] = s * s;  // periodic Hann
    window_energy += window[j] * window[j];
  }
  std::vector<std::complex<double>> twiddle(n);
  for (int m = 0; m < n; ++m) twiddle[m] = std::polar(1.0, -2.0 * M_PI * m / n);
  out.frequency_hz.resize(bins);
  out.density.assign(bins, 0.0);
  for (int k = 0; k < bins; ++k) out.frequency_hz[k] = k * out.resolution_hz;

  const int hop = std::max(1, n / 2);
  std::vector<double> segment(n);
  for (int start = 0; start + n <= size; start += hop) {
    double mean = 0.0;
    for (int j = 0; j < n; ++j) mean += x[start + j];
    mean /= n;
    for (int j = 0; j < n; ++j) segment[j] = window[j] * (x[start + j] - mean);
    for (int k = 0; k < bins; ++k) {
      std::complex<double> sum = 0.0;
      long index = 0;  // j·k mod n
      for (int j = 0; j < n; ++j) {
        sum += segment[j] * twiddle[index];
        index += k;
        if (index >= n) index -= n;
      }
      const double c = (k == 0 || (n % 2 == 0 && k == nyquist)) ? 1.0 : 2.0;
      out.density[k] += c * std::norm(sum) / (sample_rate_hz * window_energy);
    }
    ++out.segments;
  }
  for (double& p : out.density) p /= out.segments;
  return out;
}

}  // namespace cdpm
