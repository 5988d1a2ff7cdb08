#pragma once
// Shared fixtures of the model tests: robots with generic layouts, generic taut configurations;
// with the generic helpers of tests/support (finite differences, matrix comparisons).
#include <Eigen/Core>
#include <random>

#include "cdpm/design/fe_model.h"
#include "cdpm/runtime/robot_description.h"
#include "support/finite_difference.h"
#include "support/matrix_compare.h"

namespace cdpm::testing {

// N = 3 and N = 5 layouts with per-cable EA and ρ (no symmetry), anchors at different heights.
inline RobotDescription ThreeCableRobot() {
  RobotDescription r = PaperRobot();
  r.name = "three";
  r.anchors = {{18.0, 2.0, 9.0}, {-11.0, 16.0, 11.5}, {-7.0, -17.0, 8.0}};
  r.cables = {{859200.0, 0.0419}, {6.0e5, 0.06}, {1.1e6, 0.03}};
  r.elements_per_cable = 4;
  r.ee_mass = 15.0;
  return r;
}

inline RobotDescription FiveCableRobot() {
  RobotDescription r = PaperRobot();
  r.name = "five";
  r.anchors = {{20.0, 0.0, 10.0}, {6.0, 19.0, 12.0}, {-16.0, 12.0, 9.0}, {-15.0, -13.0, 11.0},
               {7.0, -18.0, 10.5}};
  r.cables = {{859200.0, 0.0419}, {7.0e5, 0.05}, {859200.0, 0.0419}, {1.0e6, 0.035}, {9.0e5, 0.045}};
  r.elements_per_cable = 3;
  return r;
}

// A taut, generic configuration: EE at p, interior nodes on the chords perturbed transversally,
// unstressed lengths 0.3 % shorter than the chords (seeded).
inline void GenericConfiguration(const FeModel& model, const Eigen::Vector3d& p, unsigned seed,
                                 Eigen::VectorXd* x, Eigen::VectorXd* L) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = model.elements_per_cable();
  x->resize(model.num_dofs());
  L->resize(model.num_cables());
  x->tail<3>() = p;
  for (int i = 0; i < model.num_cables(); ++i) {
    const Eigen::Vector3d a = model.anchor(i);
    (*L)[i] = 0.997 * (p - a).norm();
    for (int k = 1; k < n; ++k) {
      const Eigen::Vector3d on_chord = a + (p - a) * double(k) / n;
      x->segment<3>(model.NodeDof(i, k)) = on_chord + 0.02 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    }
  }
}

// The layouts the derivative tests run on: 0 the paper case with n = 4, 1 three cables, 2 five.
inline RobotDescription TestLayout(int which) {
  switch (which) {
    case 0: {
      RobotDescription r = PaperRobot();
      r.elements_per_cable = 4;
      return r;
    }
    case 1: return ThreeCableRobot();
    default: return FiveCableRobot();
  }
}

}  // namespace cdpm::testing
