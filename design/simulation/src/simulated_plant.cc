// The two robots the simulation runs (simulated_dynamics.h): the point mass and the platform.
#include <Eigen/Geometry>
#include <cmath>

#include "cdpm/design/platform_sag_ik.h"
#include "cdpm/design/platform_statics.h"
#include "cdpm/design/static_equilibrium.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "fe_dynamics.h"
#include "nominal_lengths.h"
#include "platform_dynamics.h"
#include "simulated_dynamics.h"

namespace cdpm::detail {

int PatternValueIndex(const Eigen::SparseMatrix<double>& m, int row, int col) {
  for (int e = m.outerIndexPtr()[col]; e < m.outerIndexPtr()[col + 1]; ++e) {
    if (m.innerIndexPtr()[e] == row) return e;
  }
  return -1;
}

void AddRayleighDamping(double alpha, double beta, const Eigen::SparseMatrix<double>& mass,
                        const Eigen::VectorXd& v, Eigen::VectorXd* f,
                        const Eigen::SparseMatrix<double>* stiffness, Eigen::SparseMatrix<double>* damping,
                        Eigen::VectorXd* product) {
  if (f && alpha > 0) {
    product->noalias() = mass * v;
    *f -= alpha * *product;
  }
  if (!damping) return;
  Eigen::Map<Eigen::VectorXd> c(damping->valuePtr(), damping->nonZeros());
  c = alpha * Eigen::Map<const Eigen::VectorXd>(mass.valuePtr(), mass.nonZeros());
  if (beta > 0) {
    CDPM_DEMAND(stiffness != nullptr);  // C = α M + β K needs the tangent
    c += beta * Eigen::Map<const Eigen::VectorXd>(stiffness->valuePtr(), stiffness->nonZeros());
  }
}

Eigen::Vector3d ChordFrameOffset(const Eigen::Vector3d& a, const Eigen::Vector3d& e, const Eigen::Vector3d& mid) {
  const Eigen::Vector3d axial = (e - a).normalized();
  Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(axial);
  if (lateral.norm() < 1e-9) lateral = Eigen::Vector3d::UnitX();
  lateral.normalize();
  const Eigen::Vector3d normal = axial.cross(lateral);
  const Eigen::Vector3d d = mid - 0.5 * (a + e);
  return {d.dot(axial), d.dot(lateral), d.dot(normal)};
}

Eigen::Vector3d FeDynamics::Cable1Midpoint(const Eigen::VectorXd& x) const {
  const int n = model_.elements_per_cable();
  const Eigen::Vector3d mid =
      n % 2 == 0 ? model_.NodePosition(x, 0, n / 2)
                 : Eigen::Vector3d(0.5 * (model_.NodePosition(x, 0, (n - 1) / 2) +
                                          model_.NodePosition(x, 0, (n + 1) / 2)));
  return ChordFrameOffset(model_.anchor(0), x.tail<3>(), mid);
}

namespace {

constexpr double kStartDifferenceStep = 1e-3;  // [s] one-sided second-order difference: O(dt²·x''')

class PointMassPlant final : public SimulatedPlant {
 public:
  explicit PointMassPlant(const FeModel& model) : model_(model) {}
  const RobotDescription& robot() const override { return model_.robot(); }
  int num_dofs() const override { return model_.num_dofs(); }
  bool is_platform() const override { return false; }
  std::unique_ptr<LengthProgram> IkLengths(const Trajectory& trajectory, IkMethod method, double duration,
                                           double interval) const override {
    return MakeIkLengths(model_, trajectory, method, duration, interval);
  }
  // Quasi-static under L_nom(t) with the d'Alembert force −m·p̈(t) on the EE.
  void QuasiStaticStart(const Trajectory& trajectory, LengthProgram* nominal, StartState start,
                        Eigen::VectorXd* x0, Eigen::VectorXd* v0) const override {
    Eigen::VectorXd L(model_.num_cables());
    auto quasi_static = [&](double t, const Eigen::VectorXd* warm, bool moving) {
      nominal->Lengths(t, &L);
      EquilibriumOptions eq;
      if (moving) eq.ee_force = -model_.robot().ee_mass * trajectory.Evaluate(t).acceleration;
      return SolveEquilibrium(model_, L, eq, warm).x;
    };
    *x0 = quasi_static(0.0, nullptr, start == StartState::kMoving);
    v0->setZero(model_.num_dofs());
    if (start == StartState::kMoving) {
      const double dt = kStartDifferenceStep;
      const Eigen::VectorXd x1 = quasi_static(dt, x0, true), x2 = quasi_static(2 * dt, &x1, true);
      *v0 = (-3.0 * *x0 + 4.0 * x1 - x2) / (2.0 * dt);
    }
  }
  std::unique_ptr<SimulatedDynamics> MakeDynamics(LengthProgram* lengths) const override {
    return std::make_unique<FeDynamics>(model_, lengths);
  }

 private:
  const FeModel& model_;
};

class PlatformPlant final : public SimulatedPlant {
 public:
  explicit PlatformPlant(const PlatformModel& model) : model_(model) {
    if (model.robot().mass_model != MassModel::kLumped) {
      throw InputError("simulation: a rigid-platform robot is simulated with the lumped mass model only "
                       "(robot mass_model = consistent)");
    }
  }
  const RobotDescription& robot() const override { return model_.robot(); }
  int num_dofs() const override { return model_.num_dofs(); }
  bool is_platform() const override { return true; }

  std::unique_ptr<LengthProgram> IkLengths(const Trajectory& trajectory, IkMethod method, double duration,
                                           double interval) const override {
    PlatformIkResult previous;
    return MakeSampledLengths(model_.num_cables(), duration, interval, [&](double t, bool first) {
      const Pose pose = PoseAt(trajectory, t);
      previous = method == IkMethod::kSag
                     ? SolvePlatformSagIk(model_, pose.position, pose.rotation, pose.motion,
                                          first ? nullptr : &previous.equilibrium)
                     : SolvePlatformMasslessIk(model_, pose.position, pose.rotation, pose.motion);
      return previous.equilibrium.L;
    });
  }

  // The FE equilibrium under L_nom(t) from the desired pose at t, with the d'Alembert wrench of
  // the trajectory's motion when moving; ω from the rotation vectors of R(t) R(0)ᵀ.
  void QuasiStaticStart(const Trajectory& trajectory, LengthProgram* nominal, StartState start,
                        Eigen::VectorXd* x0, Eigen::VectorXd* v0) const override {
    const bool moving = start == StartState::kMoving;
    Eigen::VectorXd L(model_.num_cables());
    auto quasi_static = [&](double t, const PlatformState* warm) {
      nominal->Lengths(t, &L);
      const Pose pose = PoseAt(trajectory, t);
      PlatformEquilibriumOptions options;
      if (moving) options.external = PlatformInertialWrench(model_, pose.rotation, pose.motion);
      return SolvePlatformEquilibrium(model_, L, warm ? *warm : model_.StraightState(pose.position, pose.rotation),
                                      options)
          .state;
    };
    const PlatformState q0 = quasi_static(0.0, nullptr);
    *x0 = Vector(q0, RotationVector(q0.rotation));
    v0->setZero(model_.num_dofs());
    if (!moving) return;
    const double dt = kStartDifferenceStep;
    const PlatformState q1 = quasi_static(dt, &q0), q2 = quasi_static(2 * dt, &q1);
    const Eigen::VectorXd x1 = Vector(q1, RotationVector(q1.rotation * q0.rotation.transpose()));
    const Eigen::VectorXd x2 = Vector(q2, RotationVector(q2.rotation * q0.rotation.transpose()));
    Eigen::VectorXd x0_relative = *x0;
    x0_relative.tail<3>().setZero();
    *v0 = (-3.0 * x0_relative + 4.0 * x1 - x2) / (2.0 * dt);
  }

  std::unique_ptr<SimulatedDynamics> MakeDynamics(LengthProgram* lengths) const override {
    return std::make_unique<PlatformDynamics>(model_, lengths);
  }

 private:
  struct Pose {
    Eigen::Vector3d position;
    Eigen::Matrix3d rotation;
    PlatformMotion motion;
  };
  Pose PoseAt(const Trajectory& trajectory, double t) const {
    const TrajectoryPoint point = trajectory.Evaluate(t);
    const OrientationPoint orientation = trajectory.EvaluateOrientation(t, model_.platform().orientation);
    Pose pose;
    pose.position = point.position;
    pose.rotation = orientation.rotation;
    pose.motion.acceleration = point.acceleration;
    pose.motion.angular_velocity = orientation.angular_velocity;
    pose.motion.angular_acceleration = orientation.angular_acceleration;
    return pose;
  }
  // [nodes; p; φ] (SimulationInitialState's convention).
  Eigen::VectorXd Vector(const PlatformState& q, const Eigen::Vector3d& rotation_vector) const {
    Eigen::VectorXd x(model_.num_dofs());
    x << q.nodes, q.position, rotation_vector;
    return x;
  }
  const PlatformModel& model_;
};

}  // namespace

std::unique_ptr<SimulatedPlant> MakePointMassPlant(const FeModel& model) {
  return std::make_unique<PointMassPlant>(model);
}
std::unique_ptr<SimulatedPlant> MakePlatformPlant(const PlatformModel& model) {
  return std::make_unique<PlatformPlant>(model);
}

}  // namespace cdpm::detail
