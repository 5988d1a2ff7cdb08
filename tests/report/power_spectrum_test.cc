// The report's PSD (Welch, Hann window) against closed forms: a sine on a bin puts A²/3 of its
// power A²/2 in its bin and A²/12 in each neighbour (the Hann window's DFT: 1/2, −1/4, −1/4), at
// its own frequency; a sine between bins keeps its power (Parseval); white noise is flat at
// σ²/(fs/2); bad inputs are refused.
#include "cdpm/design/power_spectrum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

std::vector<double> Sine(double amplitude, double frequency, double fs, int n, double phase = 0.3,
                         double offset = 0.0) {
  std::vector<double> x(n);
  for (int j = 0; j < n; ++j) x[j] = offset + amplitude * std::sin(2 * M_PI * frequency * j / fs + phase);
  return x;
}

TEST(PowerSpectrum, SineOnABinHasTheHannLobeOfItsPower) {
  const double fs = 200.0, A = 3.0;
  const int n = 2000;                     // 10 s: bins every 0.1 Hz
  const double f0 = 4.7;                  // bin 47
  const PowerSpectrum p = WelchPsd(Sine(A, f0, fs, n, 0.3, 5.0), fs);  // the offset is removed
  ASSERT_EQ(p.segments, 1);
  EXPECT_DOUBLE_EQ(p.resolution_hz, 0.1);
  ASSERT_EQ(p.density.size(), 1001u);
  std::size_t peak = 0;
  for (std::size_t k = 0; k < p.density.size(); ++k) {
    if (p.density[k] > p.density[peak]) peak = k;
  }
  EXPECT_NEAR(p.frequency_hz[peak], f0, 1e-12);
  const double df = p.resolution_hz;
  EXPECT_NEAR(p.density[peak] * df, A * A / 3, 1e-9);
  EXPECT_NEAR(p.density[peak - 1] * df, A * A / 12, 1e-9);
  EXPECT_NEAR(p.density[peak + 1] * df, A * A / 12, 1e-9);
  double total = 0.0;
  for (double d : p.density) total += d * df;
  EXPECT_NEAR(total, A * A / 2, 1e-9);  // nothing outside the lobe
  EXPECT_LT(p.density[0], 1e-20);       // the mean is removed
}

TEST(PowerSpectrum, SineBetweenBinsKeepsItsPowerNearItsFrequency) {
  const double fs = 100.0, A = 0.5, f0 = 7.234;
  const PowerSpectrum p = WelchPsd(Sine(A, f0, fs, 1500), fs);
  double total = 0.0, near = 0.0;
  for (std::size_t k = 0; k < p.density.size(); ++k) {
    total += p.density[k] * p.resolution_hz;
    if (std::abs(p.frequency_hz[k] - f0) < 3 * p.resolution_hz) near += p.density[k] * p.resolution_hz;
  }
  EXPECT_NEAR(total, A * A / 2, 0.01 * A * A / 2);
  EXPECT_GT(near, 0.99 * total);
}

TEST(PowerSpectrum, WelchOfWhiteNoiseIsFlatAtItsVariance) {
  const double fs = 50.0, sigma = 2.0;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<double> x(50000);
  for (double& v : x) v = normal(rng);
  const PowerSpectrum p = WelchPsd(x, fs, 500);  // 199 segments of 10 s, 50 % overlap
  EXPECT_EQ(p.segments, 199);
  double mean = 0.0;
  int count = 0;
  for (std::size_t k = 5; k + 5 < p.density.size(); ++k) mean += p.density[k], ++count;
  mean /= count;
  EXPECT_NEAR(mean, sigma * sigma / (fs / 2), 0.03 * sigma * sigma / (fs / 2));
  // The cap keeps only the bins at or below it.
  const PowerSpectrum capped = WelchPsd(x, fs, 500, 10.0);
  EXPECT_EQ(capped.frequency_hz.size(), 101u);
  EXPECT_DOUBLE_EQ(capped.density[40], p.density[40]);
}

TEST(PowerSpectrum, RefusesBadInput) {
  EXPECT_THROW(WelchPsd({1, 2, 3}, 10.0), InputError);
  EXPECT_THROW(WelchPsd(std::vector<double>(10, 1.0), 0.0), InputError);
  EXPECT_THROW(WelchPsd({1, 2, NAN, 4, 5}, 10.0), InputError);
}

}  // namespace
}  // namespace cdpm
