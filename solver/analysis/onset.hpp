#pragma once
// When the fingers appear: the onset time of a run, from the interface heights y(x) of its
// analysed frames (docs/analysis.md, "Onset"). The same definition as scripts/grt_analysis.py's
// onset_time_s, so that the ensemble summary and scripts/run_summary.py agree on one series.

#include <cstddef>
#include <vector>

namespace grt {

/// The RMS deviation of y(x) from its mean over the columns (m).
double interface_roughness_m(const double* height_m, std::size_t columns);

/// The first time_s[f] at which the interface roughness of frame f, over its interior columns
/// 1 .. columns − 2, reaches amplitude_m, or NaN if none does. The two wall columns are left out:
/// their solid fraction is a half control area's, next to the layer of grains the wall orders, and
/// a dip of it below the threshold inside a flat packing puts their interface millimetres off
/// (docs/analysis.md, "Onset"). interface_height_m holds time_s.size() rows of `columns` heights,
/// row-major. Throws std::invalid_argument if the sizes do not fit or there are fewer than 3 columns.
double onset_time_s(const std::vector<double>& time_s, const std::vector<double>& interface_height_m,
                    std::size_t columns, double amplitude_m);

}  // namespace grt
