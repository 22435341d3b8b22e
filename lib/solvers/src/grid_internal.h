// Shared by grid.cpp and grid_segments.cpp (internal to lib/solvers).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "handeye/solvers/types.h"

namespace handeye::grid_internal {

// Least-squares fixed point c (flange frame) of a set of flange poses: base_from_flange_i * c is
// the same point for every i. Returns the RMS spread of that point.
double CommonFixedPoint(const std::vector<PoseSample>& samples, const std::vector<std::size_t>& idx,
                        Eigen::Vector3d* c);

}  // namespace handeye::grid_internal
