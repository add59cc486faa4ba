#pragma once
// Shared helpers of the wrist unit tests.
#include <cmath>
#include <random>

#include "swan/common/rotation.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan::test {

inline WristModel DefaultWrist() { return WristModel::Build(WristParams{}); }

/// Rotation angle between two rotations [rad] (robust for small angles).
inline double RotationDistance(const Mat3& A, const Mat3& B) {
  const Eigen::AngleAxisd aa(Mat3(A.transpose() * B));
  return std::fabs(aa.angle());
}

inline bool AllFinite(const Vec3& v) { return v.allFinite(); }

/// Seeded uniform sampler.
struct Sampler {
  std::mt19937_64 rng;
  explicit Sampler(unsigned long seed) : rng(seed) {}
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
};

/// A random orientation R within the tilt limit (any azimuth and torsion) and its IK joint angles.
struct WristPose {
  Mat3 R;
  Vec3 theta;
};
inline WristPose RandomPose(const WristModel& m, Sampler& s) {
  const Mat3 R = TiltTorsion(s.Uniform(-kPi, kPi), s.Uniform(0, m.tilt_limit()), s.Uniform(-kPi, kPi));
  return {R, SolveIk(m, R).theta};
}

}  // namespace swan::test
