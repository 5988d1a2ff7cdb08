#pragma once
// A test hook for the fault test (tests/cli/write_fault_test.cc): with the environment variable
// CDPM_FAULT_KILL_AT=k (k >= 1), the process raises SIGKILL just before its k-th write step (the
// open, each write, the fsync, the close and the rename of a temporary file, the open and the
// fsync of its directory: WriteFileAtomically). Unset, empty or not a positive integer: no effect
// (one getenv per process). The test kills a run at every step in turn and checks that the old
// output stays intact or the new one is complete.

namespace cdpm::detail {

// One write step: counts it, and kills the process when it is the k-th.
void WriteFaultPoint();

}  // namespace cdpm::detail
