#pragma once
// The between-node pass of DesignWorkspaceSchedule (workspace_synthesis.h; docs/synthesize-command.md,
// "Between the nodes"). The sweep puts every node on the branch of its parent in the comb tree, but
// two grid neighbours on different chains can still end on different local optima (measured on the
// default region with anchor tension: the split of the feedback between K_T and K_A, a nearly flat
// direction, wanders from 0 to 1 between neighbours, and the y-mirrored K_L pattern swaps), and
// their interpolated gains then lose damping between them. The pass checks the closed loop with the
// runtime's interpolated gains at every edge midpoint, face centre and cell centre of the gain grid
// (fresh sag IK there, a = 0), against the validation's between-node criteria
// (closed_loop_criteria.h); for each failing point it re-solves the two corners whose gains differ
// most, each warm-started from the other's gains (so the pair lies on one branch), and keeps a new
// solution when the node still meets its targets and the points around the node fail less (fewer
// failing, else a higher least ζ). A design that passes everywhere is left untouched, bit for bit.
// Deterministic: the re-solves depend on the round's start only and are accepted in a fixed order.
#include <optional>
#include <string>
#include <vector>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/workspace_synthesis.h"

namespace cdpm::detail {

// The feasible nodes' gains and figures of `results` written into data->nodes.
void SetWorkspaceNodeGains(const std::vector<SynthesisResult>& results, WorkspaceScheduleData* data);

// Re-solves nodes as the header says (at most a few rounds); updates *results and the records of
// the nodes it changes, and returns the figures between the nodes (design->between_nodes).
// Every process of a distribution calls it with the same arguments; the re-solves and the
// closed-loop checks are its jobs.
WorkspaceBetweenNodes RepairBetweenNodes(const FeModel& model, const WorkspaceDesignOptions& options,
                                         const StructuralDamping& damping,
                                         const std::vector<std::optional<NominalPoint>>& nominal,
                                         JobDistribution* distribution, WorkspaceScheduleData* data,
                                         std::vector<SynthesisResult>* results,
                                         std::vector<WorkspaceNodeDesign>* records);

}  // namespace cdpm::detail
