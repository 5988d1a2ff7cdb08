// validate's notes on the anchor reference's own interpolation error (docs/validate-command.md,
// "Workspace schedules"): max |T_A,ref(p) + T_A,acc(p)·a − T_A fresh sag IK at (p, a)| over the
// evaluation points, at a = 0 and at a = (1, 1, 1)/√3 m/s². Checked against the error recomputed
// here at the cell centre from the node values (trilinear there: the mean of the 8 corners), and
// shown to include the acceleration term: with anchor_tensions_acc zeroed the second note grows to
// about max |T_A,acc·a| at the nodes. A tension-only schedule has no such note.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/workspace_synthesis.h"
#include "cdpm/design/workspace_validation.h"
#include "cdpm/runtime/workspace_schedule.h"

namespace cdpm {
namespace {

const Eigen::Vector3d kProbe = Eigen::Vector3d::Constant(1.0 / std::sqrt(3.0));  // [m/s²]

WorkspaceScheduleData SmallAnchorDesign() {
  RobotDescription robot = PaperRobot();
  robot.elements_per_cable = 2;  // a small model: seconds
  WorkspaceDesignOptions options;
  options.axes = {{UniformAxis(-1.0, 1.0, 2), UniformAxis(-1.0, 1.0, 2), UniformAxis(-0.5, 0.0, 2)}};
  options.design.threads = 2;
  options.design.synthesis.sensors.anchor_tension = true;
  const WorkspaceDesign design = DesignWorkspaceSchedule(robot, options);
  EXPECT_TRUE(design.ok());
  return design.schedule;
}

// The value of the note starting with `prefix` [N]; NaN when there is none.
double NoteValue(const WorkspaceValidationReport& report, const std::string& prefix) {
  for (const std::string& note : report.notes) {
    if (note.rfind(prefix, 0) != 0) continue;
    const std::size_t unit = note.find(" N (");  // "... fresh IK| 1.54 N (0.82 % ..."
    const std::size_t start = note.rfind(' ', unit - 1) + 1;
    return std::stod(note.substr(start, unit - start));
  }
  return std::nan("");
}

struct AnchorNotes {
  double at_rest, accelerated;
};

AnchorNotes Validate(const WorkspaceScheduleData& data) {
  WorkspaceValidationOptions options;
  options.threads = 2;
  options.simulate = false;
  options.random_points = 20;
  const WorkspaceValidationReport report = ValidateWorkspaceSchedule(WorkspaceSchedule::FromData(data), options);
  for (const std::string& note : report.notes) std::printf("note: %s\n", note.c_str());
  return {NoteValue(report, "anchor reference interpolation error (a = 0)"),
          NoteValue(report, "anchor reference interpolation error (a = (1, 1, 1)")};
}

TEST(WorkspaceAnchorReference, ValidateReportsItsOwnInterpolationErrorWithTheAccelerationTerm) {
  const WorkspaceScheduleData data = SmallAnchorDesign();
  ASSERT_EQ(data.nodes.size(), 8u);
  const AnchorNotes notes = Validate(data);
  ASSERT_TRUE(std::isfinite(notes.at_rest) && std::isfinite(notes.accelerated));

  // The cell centre, recomputed: the mean of the corners against a fresh sag IK.
  const FeModel model(data.robot);
  const Eigen::Vector3d centre(0.0, 0.0, -0.25);
  Eigen::VectorXd mean0 = Eigen::VectorXd::Zero(4), mean_a = Eigen::VectorXd::Zero(4);
  double acc_term = 0.0;  // max |T_A,acc·a| at the nodes [N]
  for (const WorkspaceNode& node : data.nodes) {
    mean0 += node.anchor_tensions_ref / 8.0;
    mean_a += (node.anchor_tensions_ref + node.anchor_tensions_acc * kProbe) / 8.0;
    acc_term = std::max(acc_term, (node.anchor_tensions_acc * kProbe).cwiseAbs().maxCoeff());
  }
  const double centre0 =
      (mean0 - SolveInverseKinematics(model, centre, Eigen::Vector3d::Zero(), IkMethod::kSag).tension_anchor_end)
          .cwiseAbs()
          .maxCoeff();
  const double centre_a =
      (mean_a - SolveInverseKinematics(model, centre, kProbe, IkMethod::kSag).tension_anchor_end).cwiseAbs().maxCoeff();
  std::printf("cell centre: %.4g N at rest, %.4g N accelerated; max |T_A,acc a| %.4g N\n", centre0, centre_a, acc_term);
  // The notes are maxima over the points, the cell centre among them (3 significant digits printed).
  EXPECT_GE(notes.at_rest, centre0 * (1 - 5e-3));
  EXPECT_GE(notes.accelerated, centre_a * (1 - 5e-3));
  EXPECT_GT(acc_term, 5.0 * notes.accelerated) << "the acceleration term is too small here to show anything";

  // Without the acceleration term the accelerated error is about that term (the a = 0 note stays).
  WorkspaceScheduleData zeroed = data;
  for (WorkspaceNode& node : zeroed.nodes) node.anchor_tensions_acc.setZero();
  const AnchorNotes without = Validate(zeroed);
  EXPECT_EQ(without.at_rest, notes.at_rest);
  EXPECT_GT(without.accelerated, 0.8 * acc_term);
  EXPECT_LT(without.accelerated, 1.2 * acc_term + notes.accelerated);
}

TEST(WorkspaceAnchorReference, NoNoteWithoutTheAnchorSensor) {
  WorkspaceScheduleData data = SmallAnchorDesign();
  data.sensors.anchor_tension = false;
  for (WorkspaceNode& node : data.nodes) {
    node.K_A.resize(0, 0);
    node.anchor_tensions_ref.resize(0);
    node.anchor_tensions_acc.resize(0, 0);
  }
  const AnchorNotes notes = Validate(data);
  EXPECT_TRUE(std::isnan(notes.at_rest));
  EXPECT_TRUE(std::isnan(notes.accelerated));
}

}  // namespace
}  // namespace cdpm
