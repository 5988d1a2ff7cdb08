#pragma once
// The robot file (docs/robot-format.md): a CDPM with N >= 3 heavy cables and a point-mass
// end-effector (version 1), or N >= 6 cables and a rigid 6-DOF platform (version 2,
// docs/model.md §9). The gain-schedule file embeds it, so the runtime owns its parsing and its
// fingerprint.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace cdpm {

enum class MassModel { kLumped, kConsistent };

struct CableProperties {
  double axial_stiffness = 0.0;  // EA [N]
  double mass_per_length = 0.0;  // rho [kg/m]
};

// The rigid platform of a version-2 robot (docs/model.md §9); its mass is RobotDescription::ee_mass.
struct RigidPlatform {
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // I_G [kg m^2]: about the centre of mass G,
                                                       // body frame, symmetric positive definite
  std::vector<Eigen::Vector3d> attachments;  // b_i [m]: body frame, relative to G; N entries
  Eigen::Vector3d orientation = Eigen::Vector3d::Zero();  // nominal R, rotation vector [rad]
};

struct RobotDescription {
  std::string name;                     // free text, not part of the fingerprint
  std::vector<Eigen::Vector3d> anchors;  // A_i [m], world frame, z up; N entries
  double ee_mass = 0.0;                  // m [kg]: the point mass, or the platform's mass
  std::optional<RigidPlatform> platform;  // version 2; none: a point-mass EE (version 1)
  std::vector<CableProperties> cables;   // per cable, overrides already applied; N entries
  int elements_per_cable = 0;            // n >= 1
  MassModel mass_model = MassModel::kLumped;
  double rayleigh_alpha = 0.0;  // C_d = alpha M + beta K; alpha [1/s]
  double rayleigh_beta = 0.0;   // beta [s]
  double tension_min = 0.0;     // T_min [N] of the tension distribution
  double tension_max = 0.0;     // T_max [N]
  double gravity = 9.81;        // g [m/s^2] along -z

  int num_cables() const { return static_cast<int>(anchors.size()); }
};

// The physically meaningful range of every numeric field (docs/robot-format.md, "Limits"). They
// keep the model's numerics well inside double precision: a file outside them is refused on load
// with the rule in the message, so no invariant of the FE model can break on input.
struct RobotLimit {
  double min, max;
  const char* unit;
};
struct RobotLimits {
  int max_cables = 12;              // N: 3 … 12 anchors
  int max_elements_per_cable = 50;  // n: 1 … 50 (ndof = 3 (N (n − 1) + 1) <= 1767)
  RobotLimit anchor_coordinate{-1e4, 1e4, "m"};
  RobotLimit ee_mass{1e-3, 1e5, "kg"};
  RobotLimit axial_stiffness{1e2, 1e11, "N"};  // EA
  RobotLimit mass_per_length{1e-6, 1e3, "kg/m"};  // rho, or exactly 0 with n = 1
  RobotLimit rayleigh_alpha{0.0, 1e3, "1/s"};
  RobotLimit rayleigh_beta{0.0, 1.0, "s"};
  RobotLimit tension{0.0, 1e8, "N"};  // tension_limits.min and .max
  RobotLimit gravity{0.0, 100.0, "m/s^2"};
  // Version 2 (platform): N >= 6 cables; every inertia entry and every eigenvalue of I_G; every
  // attachment coordinate; the nominal orientation's angle |rotation vector|.
  int min_platform_cables = 6;
  RobotLimit inertia{-1e9, 1e9, "kg m^2"};
  RobotLimit attachment_coordinate{-1e3, 1e3, "m"};
  double max_orientation_angle = 3.141592653589793;  // [rad]
};
inline constexpr RobotLimits kRobotLimits{};

// The seed's paper case (docs/model.md §1): a 40 x 30 m box, anchors 10 m above the
// circle's plane, m = 20 kg, EA = 859 200 N, rho = 0.0419 kg/m, n = 5, lumped masses.
RobotDescription PaperRobot();

// Parses and validates a robot description. Throws InputError naming the JSON path as written
// in the file, the value and the rule ("robot.cable.rho: expected a number in [1e-06, 1000]
// kg/m, got 1e+308"); unknown and duplicate keys are errors. `where` prefixes every path.
RobotDescription ParseRobotJson(const std::string& json_text, const std::string& where = "robot");
RobotDescription LoadRobotFile(const std::string& path);

// Validates a description built in code (same limits; per-cable paths are "cables[i]", and
// elements_per_cable may reach twice the file's limit, for the validation's refined variant).
// For a platform: I_G symmetric (to 1e-12 relative), positive definite and a physical inertia
// (each principal moment at most the sum of the two others), N attachments in range, the nominal
// orientation's angle <= pi. These rules make the FE model well defined (a quadrifilar pendulum,
// or every attachment at G, the point-mass limit, pass); a robot file must also pass
// ValidatePlatformStructure.
void ValidateRobot(const RobotDescription& robot, const std::string& where = "robot");
// The rules of a version-2 robot file beyond ValidateRobot (no-op for a point mass): N >= 6, no
// two attachments within 1e-6 m, and the structure matrix W (docs/model.md §9) of rank 6 at the nominal pose (NominalPlatformPosition,
// the nominal orientation): attachment lines through one point or on one line are refused.
void ValidatePlatformStructure(const RobotDescription& robot, const std::string& where = "robot");
// The centre of mass of the nominal pose [m]: the anchors' centroid lowered by half the anchors'
// mean horizontal distance from it (a generic point below the anchors, for the rank test only).
Eigen::Vector3d NominalPlatformPosition(const RobotDescription& robot);
// R = exp([v]x) of a rotation vector v [rad] (Rodrigues).
Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& rotation_vector);

// The canonical JSON of the physics (per-cable properties resolved, sorted keys, shortest
// round-trip numbers; the name is left out). Two descriptions with equal physics give the same text.
std::string CanonicalRobotJson(const RobotDescription& robot);
// The robot file's own format (docs/robot-format.md), indented; ParseRobotJson reads it back.
std::string RobotToJson(const RobotDescription& robot);
// "fnv1a64:<16 hex digits>" of CanonicalRobotJson.
std::string RobotFingerprint(const RobotDescription& robot);

const char* MassModelName(MassModel model);

}  // namespace cdpm
