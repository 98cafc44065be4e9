// The node grid: the paper's 161 × 246 nodes, and control volumes that tile the cell.

#include <gtest/gtest.h>

#include "kernels/node_grid.hpp"

TEST(NodeGrid, PaperCellHas161By246Nodes) {
  const auto g = grt::NodeGrid::for_cell(0.056, 0.086, 0.35e-3);
  EXPECT_EQ(g.nx, 161);
  EXPECT_EQ(g.ny, 246);
  EXPECT_NEAR(g.width_m(), 0.056, 1e-15);
  EXPECT_NEAR(g.height_m(), 0.086, 1e-15);
  EXPECT_GE(g.dy_m, 0.35e-3);
}

TEST(NodeGrid, ControlVolumesTileTheCell) {
  for (const double spacing : {0.35e-3, 1.0e-3, 7.3e-3}) {
    const auto g = grt::NodeGrid::for_cell(0.028, 0.034, spacing);
    double sum = 0.0;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) sum += g.control_area_m2(i, j);
    EXPECT_NEAR(sum, 0.028 * 0.034, 1e-15) << "spacing " << spacing;
  }
  EXPECT_DOUBLE_EQ(grt::NodeGrid::for_cell(1, 1, 0.5).control_area_m2(0, 0), 0.0625);
}
