#pragma once
// Analytic signed distance functions of primitive shapes (in the shape frame) and helpers for the
// geometry tests.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

#include "dcgplan/core/pose.hpp"

namespace dcgplan::geometry::testing {

inline double sdBox(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = p.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

inline double sdSphere(const Eigen::Vector3d& p, double r) { return p.norm() - r; }

inline double sdCylinder(const Eigen::Vector3d& p, double r, double length) {
  const Eigen::Vector2d d(std::hypot(p.x(), p.y()) - r, std::abs(p.z()) - 0.5 * length);
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

inline double sdCapsule(const Eigen::Vector3d& p, double r, double length) {
  const double z = std::clamp(p.z(), -0.5 * length, 0.5 * length);
  return (p - Eigen::Vector3d(0, 0, z)).norm() - r;
}

// Closest point of a box (centred, half extents) to a point outside or inside it: clamping.
inline Eigen::Vector3d clampToBox(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  return p.cwiseMax(-half).cwiseMin(half);
}

// Closest points between segments p0-p1 and q0-q1 (distance squared returned, points via out).
inline double segmentSegment(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                             const Eigen::Vector3d& q1, Eigen::Vector3d* cp, Eigen::Vector3d* cq) {
  // Robust brute-force refinement: minimise over s with the inner problem solved exactly.
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0;
  auto inner = [&](double s, double* t_out) {
    const Eigen::Vector3d p = p0 + s * d1;
    double t = d2.squaredNorm() > 0 ? std::clamp((p - q0).dot(d2) / d2.squaredNorm(), 0.0, 1.0) : 0.0;
    *t_out = t;
    return (p - q0 - t * d2).squaredNorm();
  };
  // The function of s is convex: golden-section search to machine precision.
  double lo = 0.0, hi = 1.0, t = 0.0;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int i = 0; i < 200; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    double ta, tb;
    if (inner(a, &ta) < inner(b, &tb))
      hi = b;
    else
      lo = a;
  }
  const double s = 0.5 * (lo + hi);
  const double d2min = inner(s, &t);
  if (cp) *cp = p0 + s * d1;
  if (cq) *cq = q0 + t * d2;
  return d2min;
}

inline Pose randomPose(std::mt19937& rng, double position_range) {
  std::uniform_real_distribution<double> u(-position_range, position_range);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  Pose pose = Pose::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return pose;
}

inline Pose translation(double x, double y, double z) {
  Pose pose = Pose::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

}  // namespace dcgplan::geometry::testing
