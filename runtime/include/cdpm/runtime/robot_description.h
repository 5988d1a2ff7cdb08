#pragma once
// The robot file (docs/robot-format.md): a point-mass CDPM with N >= 3 heavy cables.
// The gain-schedule file embeds it, so the runtime owns its parsing and its fingerprint.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace cdpm {

enum class MassModel { kLumped, kConsistent };

struct CableProperties {
  double axial_stiffness = 0.0;  // EA [N]
  double mass_per_length = 0.0;  // rho [kg/m]
};

struct RobotDescription {
  std::string name;                     // free text, not part of the fingerprint
  std::vector<Eigen::Vector3d> anchors;  // A_i [m], world frame, z up; N entries
  double ee_mass = 0.0;                  // m [kg]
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

// The seed's paper case (shared/docs/model.md §1): a 40 x 30 m box, anchors 10 m above the
// circle's plane, m = 20 kg, EA = 859 200 N, rho = 0.0419 kg/m, n = 5, lumped masses.
RobotDescription PaperRobot();

// Parses and validates a robot description. Throws InputError naming the JSON path, the value
// and the rule ("robot.anchors[2]: expected 3 numbers, got 2"). `where` prefixes every path.
RobotDescription ParseRobotJson(const std::string& json_text, const std::string& where = "robot");
RobotDescription LoadRobotFile(const std::string& path);

// Validates a description built in code; same messages as the parser.
void ValidateRobot(const RobotDescription& robot, const std::string& where = "robot");

// The canonical JSON of the physics (per-cable properties resolved, sorted keys, shortest
// round-trip numbers; the name is left out). Two descriptions with equal physics give the same text.
std::string CanonicalRobotJson(const RobotDescription& robot);
// The robot file's own format (docs/robot-format.md), indented; ParseRobotJson reads it back.
std::string RobotToJson(const RobotDescription& robot);
// "fnv1a64:<16 hex digits>" of CanonicalRobotJson.
std::string RobotFingerprint(const RobotDescription& robot);

const char* MassModelName(MassModel model);

}  // namespace cdpm
