// Fixed-capacity joint-space vectors and matrices.
//
// armloop runs arms of any number of joints n (known only at run time, from the plant model), yet
// the per-step path must not allocate. Eigen's "dynamic size, fixed maximum" types give both: the
// storage is inline (kMaxJoints entries), the size is n. Resizing within the capacity never
// touches the heap.
#pragma once

#include <Eigen/Core>

namespace armloop {

// Largest arm armloop carries. Equals MAX_JOINTS in idl/armloop.idl (checked where both are seen).
inline constexpr int kMaxJoints = 16;

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;
using JointMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxJoints, kMaxJoints>;

}  // namespace armloop
