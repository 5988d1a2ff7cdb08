// ThreadedWorkspaceDistribution (workspace_distribution.h).
#include "cdpm/design/workspace_distribution.h"

#include <mutex>

#include "cdpm/design/parallel_for.h"

namespace cdpm {

void ThreadedWorkspaceDistribution::RunStage(int count, const std::function<WorkspaceChainOutcome(int)>& solve,
                                             const std::function<void(int)>& done,
                                             std::vector<WorkspaceChainOutcome>* outcomes) {
  outcomes->assign(static_cast<std::size_t>(count), WorkspaceChainOutcome());
  std::mutex done_mutex;
  detail::ParallelFor(count, threads_, [&](int c) {
    (*outcomes)[c] = solve(c);
    std::lock_guard<std::mutex> lock(done_mutex);
    if (done) done(c);
  });
}

}  // namespace cdpm
