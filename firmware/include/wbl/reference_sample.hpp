#pragma once
/// @file reference_sample.hpp
/// One sample of the whole-body reference xi(t) = [EE position, EE velocity, base pose] that the T-KMP produces and
/// the controller tracks (paper §2.2, §2.3).
#include "wbl/types.hpp"

namespace wbl {

struct ReferenceSample {
  double t = 0.0;                       ///< [s] reference time (T-KMP input)
  Vec3 ee_position = Vec3::Zero();      ///< x_d [m], frame W
  Vec3 ee_velocity = Vec3::Zero();      ///< dx_d [m/s], frame W
  BaseVec base_pose = BaseVec::Zero();  ///< q_b,d = [x m, y m, yaw rad], frame W
};

}  // namespace wbl
