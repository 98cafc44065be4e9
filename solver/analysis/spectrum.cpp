#include "solver/analysis/spectrum.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include "kernels/types/math_constants.hpp"

namespace grt {

namespace {

// FFTW's planner (plan creation and destruction) is not thread-safe; execution is.
std::mutex& fftw_planner_mutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

// The input and output buffers of one r2c transform and its plan; FFTW aligns the buffers.
struct LineSpectrum::FftwPlan {
  double* samples = nullptr;
  fftw_complex* coefficients = nullptr;
  fftw_plan plan = nullptr;
};

void LineSpectrum::FftwPlanDeleter::operator()(FftwPlan* p) const {
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    if (p->plan) fftw_destroy_plan(p->plan);
  }
  fftw_free(p->coefficients);
  fftw_free(p->samples);
  delete p;
}

LineSpectrum::LineSpectrum(int sample_count, double spacing_m)
    : sample_count_(sample_count), spacing_m_(spacing_m), power_normalisation_(0.0) {
  if (sample_count < 2) throw std::invalid_argument("a line spectrum needs at least 2 samples");
  if (!(spacing_m > 0.0 && std::isfinite(spacing_m)))
    throw std::invalid_argument("line spectrum sample spacing must be positive and finite");
  const int n = sample_count;
  double window_energy = 0.0;
  for (int i = 0; i < n; ++i) {
    window_.push_back(0.54 - 0.46 * std::cos(2.0 * pi * i / n));
    window_energy += window_.back() * window_.back();
  }
  power_normalisation_ = 1.0 / (n * window_energy);
  for (int m = 1; m <= n / 2; ++m) k_per_m_.push_back(m / (n * spacing_m));

  plan_.reset(new FftwPlan);
  plan_->samples = fftw_alloc_real(std::size_t(n));
  plan_->coefficients = fftw_alloc_complex(std::size_t(n / 2 + 1));
  if (!plan_->samples || !plan_->coefficients) throw std::bad_alloc();
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  plan_->plan = fftw_plan_dft_r2c_1d(n, plan_->samples, plan_->coefficients, FFTW_ESTIMATE);
  if (!plan_->plan) throw std::runtime_error("FFTW could not plan a transform of " + std::to_string(n) + " samples");
}

void LineSpectrum::add_power(const double* line, double* power_sum) {
  const int n = sample_count_;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += line[i];
  const double mean = sum / n;
  for (int i = 0; i < n; ++i) plan_->samples[i] = (line[i] - mean) * window_[i];
  fftw_execute(plan_->plan);
  for (int m = 1; m <= n / 2; ++m) {
    const double re = plan_->coefficients[m][0], im = plan_->coefficients[m][1];
    const double one_sided = 2 * m == n ? 1.0 : 2.0;  // ±m fold into m, except at Nyquist
    power_sum[m - 1] += one_sided * (re * re + im * im) * power_normalisation_;
  }
}

std::vector<double> LineSpectrum::power(const double* line) {
  std::vector<double> power(k_per_m_.size(), 0.0);
  add_power(line, power.data());
  return power;
}

std::vector<double> mean_line_spectrum(LineSpectrum& spectrum, const AnalysisField& field) {
  field.validate();
  const double spacing_mismatch = std::abs(field.dx_m - spectrum.spacing_m()) / spectrum.spacing_m();
  if (field.nx != spectrum.sample_count() || spacing_mismatch > 1e-12)
    throw std::invalid_argument("field rows of " + std::to_string(field.nx) +
                                " nodes do not match a line spectrum of " + std::to_string(spectrum.sample_count()) +
                                " samples at the same spacing");
  std::vector<double> mean(spectrum.bin_count(), 0.0);
  for (int j = 0; j < field.ny; ++j) spectrum.add_power(field.row(j), mean.data());
  for (double& s : mean) s /= field.ny;
  return mean;
}

SpectrumMoments spectrum_moments(const std::vector<double>& k_per_m, const std::vector<double>& power,
                                 double amplitude_scale) {
  if (k_per_m.size() != power.size() || power.empty())
    throw std::invalid_argument("spectrum moments need as many (and at least one) power values as wave numbers");
  SpectrumMoments moments;
  std::size_t peak = 0;
  double weighted_k = 0.0;
  for (std::size_t m = 0; m < power.size(); ++m) {
    moments.total_power += power[m];
    weighted_k += power[m] * k_per_m[m];
    if (power[m] > power[peak]) peak = m;
  }
  const double floor_amplitude = no_structure_relative_amplitude * amplitude_scale;
  moments.has_structure = moments.total_power > floor_amplitude * floor_amplitude;
  if (!moments.has_structure) return moments;
  moments.mean_k_per_m = weighted_k / moments.total_power;
  double spread = 0.0;
  for (std::size_t m = 0; m < power.size(); ++m) {
    const double dk = k_per_m[m] - moments.mean_k_per_m;
    spread += power[m] * dk * dk;
  }
  moments.sigma_k_per_m = std::sqrt(spread / moments.total_power);
  moments.peak_k_per_m = k_per_m[peak];
  return moments;
}

double max_magnitude(const std::vector<double>& values) {
  double largest = 0.0;
  for (const double v : values) largest = std::max(largest, std::abs(v));
  return largest;
}

}  // namespace grt
