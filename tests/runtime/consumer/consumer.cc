// Loads a schedule and runs one controller step through the installed C++ headers.
#include <cdpm/runtime/gain_schedule.h>
#include <cdpm/runtime/input_error.h>
#include <cdpm/runtime/vibration_controller.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    cdpm::VibrationController controller(cdpm::LoadGainSchedule(argv[1]));
    const int n = controller.num_cables();
    Eigen::VectorXd tensions = controller.schedule().data().samples[0].tensions_ref;
    tensions[0] += 1.0;
    Eigen::VectorXd command(n);
    controller.Step(0.0, tensions, Eigen::VectorXd::Zero(n), command);
    std::printf("consumer: N = %d, u_0 = %.6g\n", n, command[0]);
    return command[0] > 0 ? 0 : 1;  // the example's K_T(0,0) < 0: a tension rise pays cable out
  } catch (const cdpm::InputError& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
