#pragma once
namespace cdpm::detail {
// Ipopt 3.11 (Debian 12) solves its linear systems with MUMPS, which is not thread-safe: two
// Ipopt runs in two threads crash (coin-or/Ipopt#733; Ipopt >= 3.14 adds a mutex itself).
// mumps_serialization.cc interposes `dmumps_c` with a version that holds a process-wide mutex
// around the real one, so concurrent Ipopt runs are safe while everything else they do (the
// eigen-decompositions of the callbacks) still runs in parallel. Calling this function links the
// interposer into the executable (a static library member is only linked when referenced);
// it returns true once the real dmumps_c has been found.
bool SerializeMumpsCalls();
}  // namespace cdpm::detail
