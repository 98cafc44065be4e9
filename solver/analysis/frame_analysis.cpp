#include "solver/analysis/frame_analysis.hpp"

#include <cmath>
#include <stdexcept>

namespace grt {

FrameAnalyzer::FrameAnalyzer(int nx, double dx_m, double interface_threshold)
    : spectrum_(nx, dx_m), interface_threshold_(interface_threshold) {
  if (!std::isfinite(interface_threshold)) throw std::invalid_argument("interface threshold must be finite");
}

FrameAnalysis FrameAnalyzer::analyze(const AnalysisField& solid_fraction) {
  FrameAnalysis a;
  a.mean_line_spectrum = mean_line_spectrum(spectrum_, solid_fraction);  // validates the field
  a.solid_fraction_moments = spectrum_moments(k_per_m(), a.mean_line_spectrum, max_magnitude(solid_fraction.values));
  a.interface = find_interface(solid_fraction, interface_threshold_);
  a.interface_spectrum = spectrum_.power(a.interface.height_m.data());
  // Interface heights lie in [0, H]: H sets the scale below which the interface is flat.
  a.interface_moments = spectrum_moments(k_per_m(), a.interface_spectrum, solid_fraction.height_m());
  return a;
}

}  // namespace grt
