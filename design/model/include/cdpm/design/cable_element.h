#pragma once
// The two-node cable element of docs/model.md §2: tension-only, linear elastic.
#include <Eigen/Core>

namespace cdpm {

struct CableElementState {
  double chord = 0.0;                  // Lc = |x_b − x_a| [m]
  Eigen::Vector3d direction;           // e = (x_b − x_a)/Lc, anchor side to EE side
  double tension = 0.0;                // T = EA·(Lc − l)/l when Lc > l, else 0 (slack) [N]
  bool slack = true;                   // Lc <= l: zero tension and zero stiffness
  // K_e = (EA/l)·e eᵀ + (T/Lc)·(I − e eᵀ) [N/m]; zero when slack. The element adds
  // [[K_e, −K_e], [−K_e, K_e]] to K = −∂F/∂x; its nodal forces are +T·e on a, −T·e on b.
  Eigen::Matrix3d stiffness;
  double dtension_dlength = 0.0;       // ∂T/∂l = −EA·Lc/l² when taut, else 0 [N/m]
};

// The element's force only (no tangent), for residual-only evaluations: the same chord,
// direction, tension and slack as EvaluateCableElement, bit for bit.
struct CableElementForce {
  double chord = 0.0;         // Lc [m]
  Eigen::Vector3d direction;  // e
  double tension = 0.0;       // T [N]; 0 when slack
  bool slack = true;          // Lc <= l
};

// x_a, x_b: node positions [m]; unstressed_length l > 0 [m]; axial_stiffness EA > 0 [N].
CableElementForce EvaluateCableElementForce(const Eigen::Vector3d& x_a, const Eigen::Vector3d& x_b,
                                            double unstressed_length, double axial_stiffness);
CableElementState EvaluateCableElement(const Eigen::Vector3d& x_a, const Eigen::Vector3d& x_b,
                                       double unstressed_length, double axial_stiffness);

}  // namespace cdpm
