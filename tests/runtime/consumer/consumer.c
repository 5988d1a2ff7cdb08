/* The installed C API from C. */
#include <cdpm/runtime/cdpm_runtime.h>
#include <stdio.h>

int main(int argc, char** argv) {
  char error[256];
  if (argc != 2) return 2;
  cdpm_schedule* schedule = cdpm_schedule_load(argv[1], error, sizeof error);
  if (schedule == NULL) {
    fprintf(stderr, "consumer_c: %s\n", error);
    return 1;
  }
  double lengths[64];
  const int range = cdpm_schedule_evaluate(schedule, 1.0, NULL, NULL, lengths, NULL);
  printf("consumer_c: N = %d, L_0(1) = %.6f, range %d\n", cdpm_schedule_num_cables(schedule),
         lengths[0], range);
  cdpm_schedule_destroy(schedule);
  return range == CDPM_RANGE_INSIDE ? 0 : 1;
}
