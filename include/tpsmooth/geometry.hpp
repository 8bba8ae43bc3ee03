#pragma once
// Points and vectors. Every path is held in 3-D; a 2-D path has z = 0 and
// dimension 2, so planar and 3-axis paths share one code path.

#include <Eigen/Core>

namespace tpsmooth {

using Vec3 = Eigen::Vector3d;

}  // namespace tpsmooth
