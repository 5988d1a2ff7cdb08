#pragma once
// Fixtures of the platform tests: three irregular rigid-platform layouts (no symmetry: per-cable
// EA and ρ, anchors at different heights, a full non-diagonal inertia, a tilted nominal
// orientation) and a generic taut configuration.
#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "cdpm/design/platform_model.h"
#include "cdpm/runtime/robot_description.h"
#include "support/finite_difference.h"
#include "support/matrix_compare.h"

namespace cdpm::testing {

// A full symmetric positive definite inertia that satisfies the triangle inequality.
inline Eigen::Matrix3d GenericInertia(double scale) {
  Eigen::Matrix3d I;
  I << 9.0, 0.7, -0.4, 0.7, 11.0, 0.9, -0.4, 0.9, 13.5;
  return scale * I;
}

// Crossing pairs (the arrangement of CoGiRo and of most suspended platforms, which gives the
// platform its torsional stiffness): `corners` corners at angles φ_j = 2π j/corners, anchors at
// φ_j ± β on a circle of radius 10 m about 10 m up, attachments at φ_j ∓ γ on the platform's top
// (0.6 m radius, 0.3 m above G); then every anchor moved by up to 1 m and every attachment by up to
// 4 cm (seeded), so that no symmetry is left. Wrench-feasible below the anchors' centroid.
inline void CrossingPairs(int corners, unsigned seed, RobotDescription* r, RigidPlatform* p) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double beta = 0.25, gamma = 0.4, pi = 3.141592653589793;
  r->anchors.clear();
  p->attachments.clear();
  for (int j = 0; j < corners; ++j) {
    for (int s : {1, -1}) {
      const double phi = 2 * pi * j / corners;
      r->anchors.push_back(Eigen::Vector3d(10.0 * std::cos(phi + s * beta), 10.0 * std::sin(phi + s * beta), 10.0) +
                           Eigen::Vector3d(u(rng), u(rng), u(rng)));
      p->attachments.push_back(Eigen::Vector3d(0.6 * std::cos(phi - s * gamma), 0.6 * std::sin(phi - s * gamma), 0.3) +
                               0.04 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
    }
  }
}

// 0: six cables (three crossing pairs), n = 3, lumped; 1: the same plus a seventh cable from
// above, n = 2, consistent mass; 2: eight cables (four crossing pairs), n = 4, lumped.
inline RobotDescription PlatformLayout(int which) {
  RobotDescription r = PaperRobot();
  r.tension_min = 10.0;
  r.tension_max = 1e5;
  RigidPlatform p;
  const std::vector<CableProperties> cables = {{8.6e5, 0.042}, {7.0e5, 0.05},  {9.0e5, 0.038},
                                               {1.0e6, 0.035}, {8.0e5, 0.045}, {9.5e5, 0.04},
                                               {7.5e5, 0.048}, {8.8e5, 0.041}};
  switch (which) {
    case 0:
      r.name = "platform-six";
      CrossingPairs(3, 3u, &r, &p);
      r.elements_per_cable = 3;
      r.ee_mass = 40.0;
      p.inertia = GenericInertia(0.5);
      p.orientation = {0.02, -0.03, 0.05};
      break;
    case 1:
      r.name = "platform-seven";
      CrossingPairs(3, 4u, &r, &p);
      r.anchors.push_back({0.7, -0.4, 12.0});
      p.attachments.push_back({0.05, 0.03, 0.45});
      r.elements_per_cable = 2;
      r.mass_model = MassModel::kConsistent;
      r.ee_mass = 55.0;
      p.inertia = GenericInertia(0.8);
      p.orientation = {-0.03, 0.02, -0.04};
      break;
    default:
      r.name = "platform-eight";
      CrossingPairs(4, 5u, &r, &p);
      r.elements_per_cable = 4;
      r.ee_mass = 30.0;
      p.inertia = GenericInertia(0.3);
      p.orientation = {0.04, 0.02, -0.03};
      break;
  }
  r.cables.assign(cables.begin(), cables.begin() + r.num_cables());
  r.platform = p;
  return r;
}

// A generic taut configuration: G at p, R = exp([θ]×) R_nominal, interior nodes on the chords
// perturbed by 2 cm, unstressed lengths 0.3 % shorter than the chords (seeded).
inline void GenericPlatformConfiguration(const PlatformModel& model, const Eigen::Vector3d& p,
                                         const Eigen::Vector3d& theta, unsigned seed,
                                         PlatformState* q, Eigen::VectorXd* L) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  *q = model.StraightState(p, RotationFromVector(theta) *
                                  RotationFromVector(model.platform().orientation));
  L->resize(model.num_cables());
  for (int i = 0; i < model.num_cables(); ++i) {
    (*L)[i] = 0.997 * (model.NodePosition(*q, i, model.elements_per_cable()) - model.anchor(i)).norm();
  }
  for (int j = 0; j < q->nodes.size(); ++j) q->nodes[j] += 0.02 * u(rng);
}

// Four vertical cables from anchors at (±a, ±b, H) to the attachments (±a, ±b, 0) in the plane of
// G, ρ = 0, n = 1, EA = 1e9 N, m = 120 kg, I_G = diag(Ixx, Iyy, m k²).
struct Quadrifilar {
  double a = 0.8, b = 0.5, H = 6.0, m = 120.0, ea = 1e9, ixx = 9.0, iyy = 14.0, k = 0.4;
  RobotDescription Robot() const {
    RobotDescription r = PaperRobot();
    r.anchors = {{a, b, H}, {-a, b, H}, {-a, -b, H}, {a, -b, H}};
    r.cables.assign(4, CableProperties{ea, 0.0});
    r.elements_per_cable = 1;
    r.ee_mass = m;
    r.tension_min = 1.0;
    r.tension_max = 1e6;
    RigidPlatform p;
    p.attachments = {{a, b, 0}, {-a, b, 0}, {-a, -b, 0}, {a, -b, 0}};
    p.inertia = Eigen::Vector3d(ixx, iyy, m * k * k).asDiagonal();
    r.platform = p;
    return r;
  }
};

// The point-mass limit of a version-1 robot: the same robot with a platform whose every
// attachment is at G and whose inertia is tiny (1e-6 kg m²), allowed in code, refused in files.
inline RobotDescription PointMassLimit(RobotDescription robot) {
  RigidPlatform p;
  p.attachments.assign(robot.num_cables(), Eigen::Vector3d::Zero());
  p.inertia = 1e-6 * Eigen::Matrix3d::Identity();
  robot.platform = p;
  return robot;
}

}  // namespace cdpm::testing
