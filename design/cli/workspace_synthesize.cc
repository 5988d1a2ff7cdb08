// cdpm-design synthesize --region: the workspace schedule (docs/model.md §10).
#include "workspace_synthesize.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cdpm/design/number_format.h"
#include "cdpm/design/workspace_synthesis.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/workspace_schedule.h"
#include "option_limits.h"
#include "workspace_mpi.h"

namespace cdpm::cli {
namespace {

// Progress with an ETA on stderr: redrawn in place on a terminal, a line every 10 % otherwise.
class EtaPrinter final {
 public:
  EtaPrinter() : tty_(::isatty(STDERR_FILENO) == 1), start_(std::chrono::steady_clock::now()) {}
  void operator()(int done, int total) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done > 0 ? elapsed * (total - done) / done : 0.0;
    const int tenth = total > 0 ? 10 * done / total : 10;
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = total > 0 ? kWidth * done / total : kWidth;
      std::fprintf(stderr, "\rworkspace [%s%s] %d/%d  %.0f s elapsed, ETA %.0f s ", std::string(filled, '#').c_str(),
                   std::string(kWidth - filled, '.').c_str(), done, total, elapsed, eta);
      if (done == total) std::fputc('\n', stderr);
      std::fflush(stderr);
    } else if (tenth != last_tenth_) {
      std::fprintf(stderr, "synthesize: workspace %d/%d tasks, %.1f s elapsed, ETA %.1f s\n", done, total,
                   elapsed, eta);
    }
    last_tenth_ = tenth;
  }

 private:
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  int last_tenth_ = -1;
};

}  // namespace

void AddWorkspaceOptions(ArgParser* parser) {
  parser->AddOption("region", "XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX",
                    "design a workspace schedule over this box [m] instead of along a trajectory");
  parser->AddFlag("workspace",
                  "design the paper case's default workspace schedule ([-5,5]x[-4,4]x[-3,1] m, gains on "
                  "--grid 6,5,3, L0 on --nominal-grid 21,17,9); --region, --grid, --nominal-grid override");
  parser->AddOption("grid", "NX,NY,NZ",
                    "workspace: gain nodes per axis (uniform), each >= 2; default: at most 2 m apart (then L0\n"
                    "also on a nominal grid at most 0.5 m apart)");
  parser->AddOption("nominal-grid", "NX,NY,NZ",
                    "workspace: a finer grid for L0 alone (uniform over the region), each >= 2");
  parser->AddFlag("no-warm-start", "workspace: every node from the synthesis' own start (no sweep)");
  parser->AddOption("workspace-nominal", "KIND", "workspace: interpolation of L0: linear | cubic", "cubic");
}

bool WantsWorkspaceSchedule(const ArgParser& parser) {
  if (parser.Given("region") || parser.Flag("workspace")) return true;
  for (const char* name : {"grid", "nominal-grid", "no-warm-start", "workspace-nominal"}) {
    if (parser.Given(name)) {
      throw InputError(std::string("synthesize: --") + name +
                       " applies to a workspace schedule only: give --region XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX "
                       "(or --workspace)");
    }
  }
  return false;
}

static int RunWorkspaceDesign(const RobotDescription& robot, const WorkspaceDesignOptions& ws,
                              const std::string& out_path, bool json, JobDistribution* distribution);

namespace {

// "NX,NY,NZ" of --<name>: integers in [2, 1000].
std::array<int, 3> GridCounts(const ArgParser& parser, const std::string& name) {
  const Eigen::VectorXd grid = parser.Numbers(name, 3, 1000);
  std::array<int, 3> counts{};
  for (int d = 0; d < 3; ++d) {
    const double n = grid[d];
    if (!(n >= 2 && n <= 1000 && n == std::floor(n))) {
      throw InputError("synthesize: --" + name + " " + parser.String(name) + ": expected integers in [2, 1000]");
    }
    counts[static_cast<std::size_t>(d)] = static_cast<int>(n);
  }
  return counts;
}

}  // namespace

int RunWorkspaceSynthesize(const ArgParser& parser, const RobotDescription& robot,
                           const DesignOptions& options, const std::string& out_path, bool json) {
  if (options.baseline) throw InputError("synthesize: --baseline is not available with --region (yet)");
  WorkspaceDesignOptions ws;
  ws.design = options;
  const bool workspace = parser.Flag("workspace");
  if (workspace) {
    if (RobotFingerprint(robot) != RobotFingerprint(PaperRobot())) {
      throw InputError("synthesize: --workspace is the paper robot's default region; give --region and --grid "
                       "for this robot");
    }
    SetPaperWorkspaceDefault(&ws);
  }
  const char* names = "xyz";
  if (parser.Given("region")) {
    const Eigen::VectorXd region = parser.Numbers("region", 6, kOptionLimits.max_position);
    Eigen::Vector3d lo, hi;
    for (int d = 0; d < 3; ++d) {
      lo[d] = region[2 * d], hi[d] = region[2 * d + 1];
      if (!(hi[d] > lo[d])) {
        throw InputError(std::string("synthesize: --region: ") + names[d] + "max = " + FormatShortest(hi[d]) +
                         " must be greater than " + names[d] + "min = " + FormatShortest(lo[d]));
      }
    }
    // Without --grid the default spacings; --grid alone (no --workspace) keeps one grid.
    ws.axes = SpacedAxes(lo, hi, kDefaultGainSpacing);
    ws.nominal_axes = SpacedAxes(lo, hi, kDefaultNominalSpacing);
    if (parser.Given("grid") && !workspace) ws.nominal_axes = {};
  }
  const auto regrid = [&](std::array<std::vector<double>, 3>* axes, const std::array<int, 3>& counts) {
    for (std::size_t d = 0; d < 3; ++d) (*axes)[d] = UniformAxis(ws.axes[d].front(), ws.axes[d].back(), counts[d]);
  };
  if (parser.Given("grid")) regrid(&ws.axes, GridCounts(parser, "grid"));
  if (parser.Given("nominal-grid")) regrid(&ws.nominal_axes, GridCounts(parser, "nominal-grid"));
  // A nominal grid no finer than the gain grid on any axis adds nothing.
  if (ws.has_nominal_grid() && !parser.Given("nominal-grid")) {
    bool finer = false;
    for (std::size_t d = 0; d < 3; ++d) finer = finer || ws.nominal_axes[d].size() > ws.axes[d].size();
    if (!finer) ws.nominal_axes = {};
  }
  ws.warm_start = !parser.Flag("no-warm-start");
  const std::string nominal = parser.Choice("workspace-nominal", {"linear", "cubic"});
  WorkspaceInterpolationFromName(nominal, &ws.nominal_interpolation);
  // Under mpirun: the chains across the ranks (docs/cluster.md); rank 0 prints and writes.
  std::unique_ptr<JobDistribution> mpi;
  if (StartedByMpiLauncher()) mpi = JoinMpiWorld("synthesize");
  if (mpi && mpi->processes() > 1) {
    return RunOnThisRank("synthesize", *mpi, [&] { return RunWorkspaceDesign(robot, ws, out_path, json, mpi.get()); });
  }
  return RunWorkspaceDesign(robot, ws, out_path, json, nullptr);
}

static int RunWorkspaceDesign(const RobotDescription& robot, const WorkspaceDesignOptions& ws,
                              const std::string& out_path, bool json, JobDistribution* distribution) {
  const DesignOptions& options = ws.design;
  const bool root = distribution == nullptr || distribution->process() == 0;
  const int processes = distribution ? distribution->processes() : 1;
  const std::vector<double>& ax = ws.axes[0], &ay = ws.axes[1], &az = ws.axes[2];
  const int count = static_cast<int>(ax.size() * ay.size() * az.size());
  if (root) {
      std::fprintf(stderr,
                 "synthesize: workspace region [%g, %g] x [%g, %g] x [%g, %g] m, grid %d x %d x %d (%d nodes), "
                 "%s warm starts, %d thread(s)\n",
                 ax.front(), ax.back(), ay.front(), ay.back(), az.front(), az.back(), static_cast<int>(ax.size()),
                 static_cast<int>(ay.size()), static_cast<int>(az.size()), count,
                 ws.warm_start ? "comb-tree" : "no", options.threads);
    if (ws.has_nominal_grid()) {
      const std::size_t mx = ws.nominal_axes[0].size(), my = ws.nominal_axes[1].size(), mz = ws.nominal_axes[2].size();
      std::fprintf(stderr, "synthesize: L0 also on a nominal grid %zu x %zu x %zu (%zu nodes, sag IK only)\n", mx, my,
                   mz, mx * my * mz);
    }
    if (processes > 1) std::fprintf(stderr, "synthesize: %d MPI processes, chains handed out by rank 0\n", processes);
  }
  EtaPrinter printer;
  const WorkspaceDesign design =
      DesignWorkspaceSchedule(robot, ws, [&](int done, int total) { printer(done, total); }, distribution);
  if (!root) return design.ok() ? 0 : 1;
  for (const std::string& note : design.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
  double z_min = INFINITY, s_min = INFINITY, abscissa = -INFINITY, node_time = 0.0;
  int feasible = 0;
  for (std::size_t i = 0; i < design.schedule.nodes.size(); ++i) {
    const WorkspaceNode& node = design.schedule.nodes[i];
    if (!node.feasible) continue;
    ++feasible;
    z_min = std::min(z_min, node.min_ee_damping);
    s_min = std::min(s_min, node.min_ee_decay);
    abscissa = std::max(abscissa, node.spectral_abscissa);
    node_time += design.nodes[i].wall_time_s;
  }
  std::FILE* out = json ? stderr : stdout;
  std::fprintf(out,
               "nodes: %d feasible of %d; min EE damping %.4f, min EE decay %.4f 1/s, max spectral abscissa "
               "%.3e 1/s\nneighbour gain jump: max %.4f, mean %.4f\nwall time %.2f s on %d thread(s), "
               "synthesis %.3f s per node (one thread)\n",
               feasible, count, z_min, s_min, abscissa, design.max_neighbour_jump, design.mean_neighbour_jump,
               design.wall_time_s, design.threads, feasible > 0 ? node_time / feasible : 0.0);
  const WorkspaceBetweenNodes& between = design.between_nodes;
  std::fprintf(out,
               "between the nodes: %d points, min EE damping %.4f at (%g, %g, %g) m, max spectral abscissa "
               "%.3e 1/s; %d failing after the sweep, %d re-solved (%d kept), %d failing\n",
               between.points, between.min_ee_damping, between.worst_at.x(), between.worst_at.y(),
               between.worst_at.z(), between.spectral_abscissa, between.failing_before, between.resolves,
               between.accepted, between.failing);
  if (json) {
    const nlohmann::json between_json = {{"points", between.points},
                                         {"min_ee_damping", between.min_ee_damping},
                                         {"worst_at", {between.worst_at.x(), between.worst_at.y(), between.worst_at.z()}},
                                         {"spectral_abscissa", between.spectral_abscissa},
                                         {"failing_before", between.failing_before},
                                         {"resolves", between.resolves},
                                         {"accepted", between.accepted},
                                         {"rounds", between.rounds},
                                         {"failing", between.failing}};
    const nlohmann::json summary = {{"nodes", count},
                                    {"between_nodes", between_json},
                                    {"feasible", feasible},
                                    {"min_ee_damping", z_min},
                                    {"min_ee_decay", s_min},
                                    {"spectral_abscissa", abscissa},
                                    {"max_neighbour_jump", design.max_neighbour_jump},
                                    {"mean_neighbour_jump", design.mean_neighbour_jump},
                                    {"wall_time_s", design.wall_time_s},
                                    {"seconds_per_node", feasible > 0 ? node_time / feasible : 0.0},
                                    {"threads", design.threads},
                                    {"processes", design.processes},
                                    {"ok", design.ok()},
                                    {"failures", design.failures},
                                    {"notes", design.notes},
                                    {"out", design.ok() ? nlohmann::json(out_path) : nlohmann::json()}};
    std::fputs((summary.dump(2) + "\n").c_str(), stdout);
  }
  if (design.processes > 1) std::fprintf(out, "processes: %d (MPI)\n", design.processes);
  if (!design.ok()) {
    for (const std::string& f : design.failures) std::fprintf(stderr, "failed: %s\n", f.c_str());
    std::fprintf(stderr, "cdpm-design synthesize: error: %zu node(s) fail; %s not written\n",
                 design.failures.size(), out_path.c_str());
    return 1;
  }
  SaveWorkspaceSchedule(WorkspaceSchedule::FromData(design.schedule), out_path);
  std::fprintf(stderr, "synthesize: wrote %s\n", out_path.c_str());
  return 0;
}

}  // namespace cdpm::cli
