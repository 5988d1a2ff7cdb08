// `mpirun -np 2 cdpm-design synthesize --region ...` (docs/cluster.md): the file of a 2-rank run
// is byte-identical to the single-process run's (date fixed), only rank 0 writes, and a failing
// node is named with the rank that solved it. Skipped when cdpm-design is built without MPI.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "cdpm/runtime/robot_description.h"
#include "cli/run_cdpm_design.h"

namespace {

#ifdef CDPM_MPIEXEC
const std::string kScratch = std::string(CDPM_BINARY_DIR) + "/tests/workspace_mpi_test." + std::to_string(getpid());

std::string SmallRobotFile() {
  cdpm::RobotDescription robot = cdpm::PaperRobot();
  robot.elements_per_cable = 2;
  const std::string path = kScratch + ".robot.json";
  std::ofstream(path) << cdpm::RobotToJson(robot);
  return path;
}

// mpirun refuses root unless told (CI runs the tests as root); --timeout turns a hang into a failure.
cdpm::testing::CommandRun RunMpi(int processes, const std::string& arguments) {
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const std::string stem = kScratch + ".run";
  const std::string command = std::string(CDPM_MPIEXEC) + " --oversubscribe --timeout 120 -np " +
                              std::to_string(processes) + " " + CDPM_BINARY_DIR + "/bin/cdpm-design " + arguments +
                              " > " + stem + ".out 2> " + stem + ".err";
  const int status = std::system(command.c_str());
  cdpm::testing::CommandRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = cdpm::testing::ReadWhole(stem + ".out");
  run.err = cdpm::testing::ReadWhole(stem + ".err");
  std::remove((stem + ".out").c_str());
  std::remove((stem + ".err").c_str());
  return run;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}
#endif

TEST(WorkspaceMpi, TwoRanksWriteTheSingleProcessFile) {
#ifndef CDPM_MPIEXEC
  GTEST_SKIP() << "cdpm-design is built without MPI (CDPM_MPI=OFF): no 2-rank run to compare";
#else
  ::setenv("SOURCE_DATE_EPOCH", "1797069179", 1);  // 2026-12-12T09:52:59Z, the same for both runs
  const std::string robot = SmallRobotFile(), single = kScratch + ".single.json", two = kScratch + ".two.json";
  const std::string design = "synthesize --robot " + robot + " --region -1,1,-1,1,-0.5,0 --grid 3,3,2 ";
  const cdpm::testing::CommandRun one = cdpm::testing::RunCdpmDesign(design + "--threads 2 --out " + single);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const cdpm::testing::CommandRun mpi = RunMpi(2, design + "--threads 1 --out " + two);
  ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
  EXPECT_NE(mpi.out.find("processes: 2 (MPI)"), std::string::npos) << mpi.out;
  EXPECT_EQ(Count(mpi.err, "synthesize: wrote "), 1u) << "only rank 0 writes:\n" << mpi.err;
  const std::string a = cdpm::testing::ReadWhole(single), b = cdpm::testing::ReadWhole(two);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "the 2-rank file differs from the single-process file: diff " << single << " " << two;
  if (a == b) {
    std::remove(single.c_str());
    std::remove(two.c_str());
  }
  std::remove(robot.c_str());
#endif
}

TEST(WorkspaceMpi, FailingNodesNameTheRankAndWriteNothing) {
#ifndef CDPM_MPIEXEC
  GTEST_SKIP() << "cdpm-design is built without MPI (CDPM_MPI=OFF): no 2-rank run";
#else
  const std::string robot = SmallRobotFile(), out = kScratch + ".failed.json";
  const cdpm::testing::CommandRun run =
      RunMpi(2, "synthesize --robot " + robot + " --region -1,1,-1,1,-0.5,0 --grid 2,2,2 --threads 1 --goal min-effort "
                "--gain-bound 0.001 --max-iterations 30 --out " + out);
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("failed: rank "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(", node 0 (0, 0, 0) at (-1, -1, -0.5) m: "), std::string::npos) << run.err;
  EXPECT_EQ(Count(run.err, "not written"), 1u) << run.err;
  EXPECT_FALSE(std::ifstream(out).good());
  std::remove(robot.c_str());
#endif
}

}  // namespace
