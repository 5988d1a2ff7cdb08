#pragma once
// The phases of DesignSchedule (schedule_synthesis.h), in the order it runs them, over the shared
// DesignState; each phase is one file. Deterministic for any thread count: work is split by
// sample, and choices between results are made in sample order afterwards.
#include <map>

#include "design_state.h"

namespace cdpm::detail {

// 0. The structural damping of the design (docs/model.md §5–6): the robot's Rayleigh
// coefficients, --beta, or kAssumedStructuralBeta for a rate actuator on a robot with none;
// stated in design.notes (nominal_synthesis.cc).
void ChooseStructuralDamping(DesignState* state);
// 1. Nominal configurations and linearisations at every sample and every time between samples (nominal_synthesis.cc).
// `known`: points already computed, by time (RefineSamples).
void ComputeNominals(DesignState* state, const std::map<double, NominalPoint>* known = nullptr);
// 1a. Samples inserted where the runtime's interpolated nominal lengths miss the IK between samples
// by more than DesignOptions::nominal_length_tolerance: at the active-set changes of the tension
// criterion (the kinks of L(s)), else halfway; the plan and the nominal points are redone, and
// the points reused (sample_refinement.cc).
void RefineSamples(DesignState* state);
// 1b. π_min and σ_min derived from the open-loop modes at the samples when the options ask for it
// (design_targets.h), stated in design.notes (nominal_synthesis.cc).
void ChooseTargets(DesignState* state);
// 2. The gains at every sample: the baseline scan, or the synthesis along the chain plan
// (nominal_synthesis.cc).
void RunBaseline(DesignState* state);
void RunChains(DesignState* state);
// 2a. Where a sample missed σ_min or ζ_target, the targets capped at what tension feedback
// reaches there (DesignOptions::reach_margin), stated in notes and the design record; true when a
// target was lowered (RunChains then solves every sample again) (reachable_targets.cc).
bool CapTargetsAtReach(DesignState* state);
// 3. One smoothing pass over the colours; false when no sample was rough (schedule_smoothing.cc).
bool SmoothingPass(DesignState* state, int pass);
// 4. The schedule and the sample table of the current gains (schedule_check.cc).
void FillSchedule(DesignState* state);
// 5. Every figure recomputed from scratch, at the samples and between them (schedule_check.cc).
void Check(DesignState* state);
// 5b. One repair round of the intervals Check found failing the criteria between samples; false when nothing changed
// (schedule_repair.cc).
bool RepairIntervals(DesignState* state, int round);
// 6. Failures, notes, and the recomputed figures into the schedule (schedule_check.cc).
void Judge(DesignState* state);
// 7. The provenance and the design record (design_record.cc).
void FillProvenance(DesignState* state);

// The schedule data of the current gains (figures zero until Judge).
ScheduleData BuildScheduleData(const DesignState& state);
// The closed loop at plan.between_times[i] with the gains `schedule` interpolates there.
ClosedLoopFigures BetweenFigures(const DesignState& state, const GainSchedule& schedule, int i);
// Whether every point between samples k and k+1 meets the criteria (closed_loop_criteria.h) with
// the gains `schedule` interpolates there.
bool IntervalPasses(const DesignState& state, const GainSchedule& schedule, int k);

}  // namespace cdpm::detail
