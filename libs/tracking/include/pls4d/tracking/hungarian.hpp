#pragma once
#include <vector>

#include <Eigen/Core>

namespace pls4d::tracking {

// Minimum-cost assignment (Hungarian / Kuhn-Munkres with potentials, O(n^2 m)) of a rectangular
// cost matrix: result[r] is the column of row r, or -1 when there are more rows than columns.
// Written here rather than taken from a library: no kept package offers one, and it is 40 lines.
// Callers forbid pairs by giving them a cost no allowed solution would pay and filter afterwards.
std::vector<int> solveAssignment(const Eigen::MatrixXd& cost);

}  // namespace pls4d::tracking
