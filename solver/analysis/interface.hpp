#pragma once
// The air–grain interface y(x) of the paper: for every column x_i, moving down from the top,
// the height where the solid fraction ρ drops below a threshold. docs/analysis.md has the
// exact rule; in short, per column:
//   1. skip the dilute layer at the top: go down from the top row (j = ny − 1) to the first
//      node with ρ ≥ threshold (the top of the packing); a column with no such node has no
//      grains and its interface is the top of the cell, y = H;
//   2. go on down through the packing to the first node j − 1 with ρ < threshold; the
//      interface lies between y_{j−1} and y_j, where the straight line through the two nodes'
//      values crosses the threshold; a column dense down to the floor has y = 0.
// "Dense" is ρ ≥ threshold, "dilute" ρ < threshold.

#include <vector>

#include "solver/analysis/analysis_field.hpp"

namespace grt {

enum class ColumnInterfaceKind {
  crossing,         ///< ρ drops below the threshold between two nodes of the column
  no_grains,        ///< every node of the column is dilute: y = H (the top of the cell)
  dense_to_bottom,  ///< dense from the top of the packing down to the floor: y = 0
};

struct ColumnInterface {
  double height_m = 0.0;
  ColumnInterfaceKind kind = ColumnInterfaceKind::crossing;
};

/// The interface of one frame: height_m[i] and kind[i] for column i = 0..nx−1.
struct InterfaceProfile {
  std::vector<double> height_m;
  std::vector<ColumnInterfaceKind> kind;
};

/// The interface in column `column` of a field that passed AnalysisField::validate().
ColumnInterface find_column_interface(const AnalysisField& solid_fraction, int column, double threshold);

/// The interface in every column. Throws std::invalid_argument for an invalid field or a
/// non-finite threshold.
InterfaceProfile find_interface(const AnalysisField& solid_fraction, double threshold);

}  // namespace grt
