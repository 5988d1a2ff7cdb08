// throw-away probe (not committed): mean J over a schedule's samples
#include <gtest/gtest.h>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include "cdpm/design/closed_loop.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/vibration_energy.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/gain_schedule.h"
namespace cdpm {
TEST(Probe, MeanJ) {
  const char* env = std::getenv("MV3_SCHEDULES");
  if (!env) GTEST_SKIP();
  std::istringstream files(env);
  std::string f;
  while (files >> f) {
    const GainSchedule schedule = LoadGainSchedule(f);
    const ScheduleData& data = schedule.data();
    const FeModel model(data.robot);
    const Trajectory circle = PaperCircle();
    const ActuatorModel actuator{data.actuator, data.winch_lag};
    const StructuralDamping damping{data.provenance.structural_alpha, data.provenance.structural_beta};
    VibrationWeights w;  // the min-vibration defaults: impulses and start 1, w_u 0.3, w_L 1
    double sum = 0, sum_imp = 0, sum_t = 0; int count = 0;
    for (const ScheduleSample& k : data.samples) {
      const double dt = 1e-3;
      const TrajectoryPoint p = circle.Evaluate(k.s), p1 = circle.Evaluate(k.s + dt), p0 = circle.Evaluate(k.s - dt);
      const NominalPoint a = ComputeNominalPoint(model, p.position, p.acceleration, IkMethod::kSag, damping, "s");
      const NominalPoint b = ComputeNominalPoint(model, p1.position, p1.acceleration, IkMethod::kSag, damping, "s");
      const NominalPoint c = ComputeNominalPoint(model, p0.position, p0.acceleration, IkMethod::kSag, damping, "s");
      const Eigen::VectorXd ldot = (b.equilibrium.L - c.equilibrium.L) / (2 * dt);
      const Gains g{k.K_T, k.K_L};
      sum += VibrationEnergy(a.linear, actuator, g, w, ldot);
      sum_imp += VibrationEnergy(a.linear, actuator, g, w, Eigen::VectorXd());
      VibrationWeights wt = w; wt.tension = 6e-4;
      sum_t += VibrationEnergy(a.linear, actuator, g, wt, ldot);
      ++count;
    }
    std::printf("%s meanJ_ee %.4g meanJ_impulses %.4g meanJ_with_wT6e-4 %.4g\n", f.c_str(), sum / count, sum_imp / count, sum_t / count);
  }
}
}  // namespace cdpm
