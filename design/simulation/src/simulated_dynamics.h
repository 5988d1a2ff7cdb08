#pragma once
// What the simulation loop (simulation.cc) needs of a robot, behind one interface for the
// point-mass FE model (FeModel, fe_dynamics.h) and the rigid platform (PlatformModel,
// platform_dynamics.h):
//  - SimulatedDynamics: the second-order system the integrator steps, with the element tensions
//    the controller measures and the EE's pose read from a state;
//  - SimulatedPlant: how a run starts (quasi-static state, nominal lengths from the IK) and the
//    dynamics it steps.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/platform_model.h"
#include "cdpm/design/simulation.h"
#include "cdpm/design/time_integration.h"
#include "cdpm/design/trajectory.h"

namespace cdpm::detail {

class EeDisturbance;  // ee_disturbance.h
class LengthProgram;  // fe_dynamics.h

class SimulatedDynamics : public SecondOrderSystem {
 public:
  // Tension of every element at the last Evaluate: N × n [N], column k−1 = element k (element n
  // ends at the EE or the platform's attachment); 0 = slack.
  virtual const Eigen::MatrixXd& element_tensions() const = 0;
  // External EE force (at G for a platform) and EE mass change (docs/model.md §11); nullptr: none.
  // Not owned, outlives this object.
  virtual void SetDisturbance(const EeDisturbance* disturbance) = 0;
  // The state convention of SimulationInitialState: a platform's x carries the absolute rotation
  // vector φ (R = exp([φ]×)); this takes R into the system and zeroes φ in *x (the integrator's
  // rotation increment, SecondOrderSystem::AcceptState). No-op for a point mass.
  virtual void AdoptInitialState(Eigen::VectorXd* /*x*/) {}

  // The EE at the state (x, v) the integrator holds: position and velocity of the EE node or of
  // the platform's G [m, m/s]; rotation body → world and angular velocity (world frame [rad/s])
  // of the platform (identity and zero for a point mass).
  virtual Eigen::Vector3d EePosition(const Eigen::VectorXd& x) const = 0;
  virtual Eigen::Vector3d EeVelocity(const Eigen::VectorXd& v) const = 0;
  virtual Eigen::Matrix3d EeRotation(const Eigen::VectorXd& /*x*/) const { return Eigen::Matrix3d::Identity(); }
  virtual Eigen::Vector3d EeAngularVelocity(const Eigen::VectorXd& /*v*/) const { return Eigen::Vector3d::Zero(); }
  // Cable 1's middle minus its chord's middle (anchor → EE end), in (axial, lateral, normal).
  virtual Eigen::Vector3d Cable1Midpoint(const Eigen::VectorXd& x) const = 0;
};

class SimulatedPlant {
 public:
  virtual ~SimulatedPlant() = default;
  virtual const RobotDescription& robot() const = 0;
  virtual int num_dofs() const = 0;
  virtual bool is_platform() const = 0;
  // The nominal lengths of the IK along the trajectory (nominal_lengths.h, MakeIkLengths).
  virtual std::unique_ptr<LengthProgram> IkLengths(const Trajectory& trajectory, IkMethod method,
                                                   double duration, double interval) const = 0;
  // The initial state when none is given: quasi-static under the nominal lengths at t = 0 with the
  // d'Alembert terms of the trajectory's motion (StartState::kMoving; at rest: the static
  // equilibrium, v = 0), in SimulationInitialState's convention.
  virtual void QuasiStaticStart(const Trajectory& trajectory, LengthProgram* nominal, StartState start,
                                Eigen::VectorXd* x0, Eigen::VectorXd* v0) const = 0;
  // The dynamics under `lengths` (not owned, outlives it).
  virtual std::unique_ptr<SimulatedDynamics> MakeDynamics(LengthProgram* lengths) const = 0;
};

// Both keep a reference to the model, which must outlive the plant.
std::unique_ptr<SimulatedPlant> MakePointMassPlant(const FeModel& model);
std::unique_ptr<SimulatedPlant> MakePlatformPlant(const PlatformModel& model);

// Position of entry (row, col) in the values of a compressed column-major matrix; −1 if absent.
int PatternValueIndex(const Eigen::SparseMatrix<double>& m, int row, int col);

// The mass-proportional part of Rayleigh damping and the damping tangent, on a fixed pattern:
// *f −= α M v (f may be null), and *damping = α M + β K (damping may be null; K = *stiffness,
// required when β > 0). The stiffness-proportional force β K v is the caller's (per element).
// product: ndof scratch. Allocation-free.
void AddRayleighDamping(double alpha, double beta, const Eigen::SparseMatrix<double>& mass,
                        const Eigen::VectorXd& v, Eigen::VectorXd* f,
                        const Eigen::SparseMatrix<double>* stiffness, Eigen::SparseMatrix<double>* damping,
                        Eigen::VectorXd* product);

// Middle of a cable minus the middle of its chord from `anchor` to `ee_end`, in the chord's frame
// (axial along it, lateral = horizontal ⟂ it, normal = axial × lateral) [m].
Eigen::Vector3d ChordFrameOffset(const Eigen::Vector3d& anchor, const Eigen::Vector3d& ee_end,
                                 const Eigen::Vector3d& middle);

}  // namespace cdpm::detail
