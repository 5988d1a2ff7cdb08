// Ipopt 3.11 backend: the Nlp as a TNLP with a dense constraint Jacobian and a limited-memory
// (L-BFGS) Hessian approximation.
#include <mutex>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "nlp.h"

namespace cdpm::detail {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class IpoptAdapter final : public Ipopt::TNLP {
 public:
  IpoptAdapter(CachedNlp* cache, const Eigen::VectorXd& x0) : cache_(cache), x0_(x0) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = cache_->nlp().num_variables();
    m = cache_->nlp().num_constraints();
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = TNLP::C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    const Eigen::VectorXd lower = cache_->nlp().lower(), upper = cache_->nlp().upper();
    for (Index i = 0; i < n; ++i) {
      x_l[i] = lower(i);
      x_u[i] = upper(i);
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = -2e19;  // Ipopt's "no bound" (nlp_lower_bound_inf = −1e19)
      g_u[j] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index i = 0; i < n; ++i) x[i] = x0_(i);
    return true;
  }
  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    if (!cache_->At(Eigen::Map<const Eigen::VectorXd>(x, n))) return false;
    obj_value = cache_->f();
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    if (!cache_->At(Eigen::Map<const Eigen::VectorXd>(x, n))) return false;
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = cache_->grad_f();
    return true;
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    if (!cache_->At(Eigen::Map<const Eigen::VectorXd>(x, n))) return false;
    Eigen::Map<Eigen::VectorXd>(g, m) = cache_->c();
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (values == nullptr) {
      for (Index j = 0, k = 0; j < m; ++j) {
        for (Index i = 0; i < n; ++i, ++k) {
          iRow[k] = j;
          jCol[k] = i;
        }
      }
      return true;
    }
    if (!cache_->At(Eigen::Map<const Eigen::VectorXd>(x, n))) return false;
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values, m,
                                                                                       n) =
        cache_->jac_c();
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_final_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  }

  const Eigen::VectorXd& x_final() const { return x_final_; }

 private:
  CachedNlp* cache_;
  Eigen::VectorXd x0_, x_final_;
};

// MUMPS (Ipopt 3.11's linear solver in Debian) keeps global state and is not thread-safe
// (coin-or/Ipopt#733): one whole Ipopt solve at a time, so concurrent designs never enter it twice.
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

NlpOutcome SolveWithIpopt(Nlp& nlp, const Eigen::VectorXd& x0, const NlpSettings& settings) {
  CachedNlp cache(&nlp, settings.constraint_tolerance);
  Ipopt::SmartPtr<IpoptAdapter> adapter = new IpoptAdapter(&cache, x0);
  NlpOutcome outcome;
  std::lock_guard<std::mutex> lock(IpoptMutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->RethrowNonIpoptException(false);
  Ipopt::OptionsList& options = *app->Options();
  options.SetIntegerValue("print_level", 0);
  options.SetStringValue("sb", "yes");  // no banner
  options.SetStringValue("hessian_approximation", "limited-memory");
  options.SetNumericValue("tol", settings.tolerance);
  options.SetNumericValue("constr_viol_tol", settings.constraint_tolerance);
  options.SetIntegerValue("max_iter", settings.max_iterations);
  options.SetStringValue("mu_strategy", "adaptive");
  const Ipopt::ApplicationReturnStatus init = app->Initialize();
  if (init != Ipopt::Solve_Succeeded) {
    outcome.native_code = static_cast<int>(init);
    outcome.message = "Ipopt initialisation failed";
    outcome.x = x0;
    return outcome;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(adapter);
  outcome.native_code = static_cast<int>(status);
  outcome.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  outcome.x = adapter->x_final().size() == x0.size() ? adapter->x_final() : x0;
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      outcome.code = NlpCode::kConverged;
      outcome.message = status == Ipopt::Solve_Succeeded ? "Ipopt: optimal solution found"
                                                         : "Ipopt: solved to acceptable level";
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      outcome.code = NlpCode::kMaxIterations;
      outcome.message = "Ipopt: maximum number of iterations exceeded";
      break;
    case Ipopt::Infeasible_Problem_Detected:
      outcome.code = NlpCode::kInfeasible;
      outcome.message = "Ipopt: converged to a point of local infeasibility";
      break;
    default:
      outcome.code = NlpCode::kFailed;
      outcome.message = "Ipopt: failed, ApplicationReturnStatus " + std::to_string(status);
      break;
  }
  if (outcome.code != NlpCode::kConverged && cache.has_best_feasible()) {
    outcome.x = cache.best_feasible();
  }
  return outcome;
}

}  // namespace cdpm::detail
