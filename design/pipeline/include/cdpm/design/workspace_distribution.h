#pragma once
// Who solves the work units of the workspace synthesis (workspace_synthesis.h): the chains of
// the spanning tree, stage by stage (the root, the z spine, the y lines, the x lines; every chain
// of a stage starts from a node of an earlier stage). The default runs a stage's chains on the
// threads of this process; cdpm-design's MPI distribution (docs/cluster.md) hands them out to
// processes. A chain's result depends only on the chain and on the earlier stages, never on who
// solves it, so the schedule is the same, bit for bit, for any distribution.
#include <exception>
#include <functional>
#include <vector>

#include "cdpm/design/gain_synthesis.h"

namespace cdpm {

// One node's synthesis, as the process that solved it reports it.
struct WorkspaceNodeOutcome {
  int index = -1;           // the node (flat grid index)
  int parent = -1;          // the node whose gains started this one (-1: none)
  int process = 0;          // the process (MPI rank) that solved it
  double wall_time_s = 0.0;  // of the synthesis alone
  SynthesisResult result;
};

// The outcomes of one chain's feasible nodes, in the chain's order.
using WorkspaceChainOutcome = std::vector<WorkspaceNodeOutcome>;

class WorkspaceDistribution {
 public:
  virtual ~WorkspaceDistribution() = default;
  // Runs chains 0 .. count − 1 of one stage: solve(c) computes chain c (on whichever process),
  // handed out in the order of c. Every process calls RunStage for every stage with the same
  // count; on return every process's `*outcomes` (resized to count) holds every chain's
  // outcome. done(c) is called on the root process, one call at a time, as chain c completes.
  // An exception of solve(c) ends the stage; the root rethrows it (naming the process when there
  // are several), the other processes throw WorkspaceRunAborted.
  virtual void RunStage(int count, const std::function<WorkspaceChainOutcome(int)>& solve,
                        const std::function<void(int)>& done, std::vector<WorkspaceChainOutcome>* outcomes) = 0;
  virtual int process() const = 0;    // this process' rank, 0: the root
  virtual int processes() const = 0;  // >= 1
};

// Thrown on a non-root process when the run ends because of a failure reported by the root.
struct WorkspaceRunAborted final : std::exception {
  const char* what() const noexcept override { return "workspace run aborted by the root process"; }
};

// One process, the chains of a stage on `threads` threads (detail::ParallelFor).
class ThreadedWorkspaceDistribution final : public WorkspaceDistribution {
 public:
  explicit ThreadedWorkspaceDistribution(int threads) : threads_(threads) {}
  void RunStage(int count, const std::function<WorkspaceChainOutcome(int)>& solve,
                const std::function<void(int)>& done, std::vector<WorkspaceChainOutcome>* outcomes) override;
  int process() const override { return 0; }
  int processes() const override { return 1; }

 private:
  int threads_;
};

}  // namespace cdpm
