#include "cdpm/design/fe_forces.h"

#include <vector>

#include "cdpm/design/cable_element.h"
#include "cdpm/runtime/demand.h"

namespace cdpm {
namespace {

// Calls visit(cable, element k = 1..n, dof_a, dof_b, state) for every element; dof −1 = anchor.
template <typename Visit>
void ForEachElement(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L,
                    Visit&& visit) {
  CDPM_DEMAND(x.size() == model.num_dofs() && L.size() == model.num_cables());
  const int n = model.elements_per_cable();
  for (int i = 0; i < model.num_cables(); ++i) {
    const double l = model.ElementLength(L, i);
    const double ea = model.axial_stiffness(i);
    for (int k = 1; k <= n; ++k) {
      const int a = model.NodeDof(i, k - 1), b = model.NodeDof(i, k);
      visit(i, k, a, b,
            EvaluateCableElement(model.NodePosition(x, i, k - 1), model.NodePosition(x, i, k), l, ea));
    }
  }
}

void AddElasticForces(int a, int b, const CableElementState& s, Eigen::VectorXd* force) {
  const Eigen::Vector3d f = s.tension * s.direction;
  if (a >= 0) force->segment<3>(a) += f;
  force->segment<3>(b) -= f;
}

}  // namespace

Eigen::VectorXd GravityForces(const FeModel& model, const Eigen::VectorXd& L) {
  const Eigen::VectorXd mass = MassMatrixDiagonal(model, L);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(model.num_dofs());
  for (int j = 2; j < model.num_dofs(); j += 3) g[j] = -mass[j] * model.gravity();
  return g;
}

void ComputeForces(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L,
                   Eigen::VectorXd* force, Eigen::MatrixXd* stiffness) {
  if (force) *force = GravityForces(model, L);
  if (stiffness) stiffness->setZero(model.num_dofs(), model.num_dofs());
  ForEachElement(model, x, L, [&](int, int, int a, int b, const CableElementState& s) {
    if (force) AddElasticForces(a, b, s, force);
    if (stiffness && !s.slack) {
      stiffness->block<3, 3>(b, b) += s.stiffness;
      if (a >= 0) {
        stiffness->block<3, 3>(a, a) += s.stiffness;
        stiffness->block<3, 3>(a, b) -= s.stiffness;
        stiffness->block<3, 3>(b, a) -= s.stiffness;
      }
    }
  });
}

void ComputeForcesSparse(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L,
                         Eigen::VectorXd* force, Eigen::SparseMatrix<double>* stiffness) {
  if (force) *force = GravityForces(model, L);
  std::vector<Eigen::Triplet<double>> triplets;
  if (stiffness) triplets.reserve(36 * model.num_cables() * model.elements_per_cable());
  auto add_block = [&](int r, int c, const Eigen::Matrix3d& block) {
    for (int q = 0; q < 3; ++q)
      for (int p = 0; p < 3; ++p) triplets.emplace_back(r + p, c + q, block(p, q));
  };
  ForEachElement(model, x, L, [&](int, int, int a, int b, const CableElementState& s) {
    if (force) AddElasticForces(a, b, s, force);
    if (!stiffness) return;
    // Slack elements add explicit zeros: the pattern depends on the model only.
    add_block(b, b, s.stiffness);
    if (a >= 0) {
      add_block(a, a, s.stiffness);
      add_block(a, b, -s.stiffness);
      add_block(b, a, -s.stiffness);
    }
  });
  if (stiffness) {
    stiffness->resize(model.num_dofs(), model.num_dofs());
    stiffness->setFromTriplets(triplets.begin(), triplets.end());
  }
}

Eigen::VectorXd MassMatrixDiagonal(const FeModel& model, const Eigen::VectorXd& L) {
  model.CheckLengths(L);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(model.num_dofs());
  const int n = model.elements_per_cable();
  for (int i = 0; i < model.num_cables(); ++i) {
    const double half = 0.5 * model.mass_per_length(i) * model.ElementLength(L, i);
    for (int k = 1; k <= n; ++k) {
      const int a = model.NodeDof(i, k - 1), b = model.NodeDof(i, k);
      if (a >= 0) mass.segment<3>(a).array() += half;
      mass.segment<3>(b).array() += half;
    }
  }
  mass.tail<3>().array() += model.robot().ee_mass;
  return mass;
}

Eigen::MatrixXd MassMatrix(const FeModel& model, const Eigen::VectorXd& L) {
  if (model.robot().mass_model == MassModel::kLumped) {
    return MassMatrixDiagonal(model, L).asDiagonal();
  }
  model.CheckLengths(L);
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(model.num_dofs(), model.num_dofs());
  const int n = model.elements_per_cable();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (int i = 0; i < model.num_cables(); ++i) {
    const double sixth = model.mass_per_length(i) * model.ElementLength(L, i) / 6.0;
    for (int k = 1; k <= n; ++k) {
      const int a = model.NodeDof(i, k - 1), b = model.NodeDof(i, k);
      mass.block<3, 3>(b, b) += 2 * sixth * I;
      if (a >= 0) {
        mass.block<3, 3>(a, a) += 2 * sixth * I;
        mass.block<3, 3>(a, b) += sixth * I;
        mass.block<3, 3>(b, a) += sixth * I;
      }
    }
  }
  mass.bottomRightCorner<3, 3>() += model.robot().ee_mass * I;
  return mass;
}

namespace {
Eigen::VectorXd ElementTensions(const FeModel& model, const Eigen::VectorXd& x,
                                const Eigen::VectorXd& L, int element) {
  Eigen::VectorXd t(model.num_cables());
  for (int i = 0; i < model.num_cables(); ++i) {
    t[i] = EvaluateCableElement(model.NodePosition(x, i, element - 1), model.NodePosition(x, i, element),
                                model.ElementLength(L, i), model.axial_stiffness(i))
               .tension;
  }
  return t;
}
}  // namespace

Eigen::VectorXd EeEndTensions(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L) {
  return ElementTensions(model, x, L, model.elements_per_cable());
}

Eigen::VectorXd AnchorEndTensions(const FeModel& model, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& L) {
  return ElementTensions(model, x, L, 1);
}

double ElasticEnergy(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L) {
  double energy = 0.0;
  ForEachElement(model, x, L, [&](int i, int, int, int, const CableElementState& s) {
    const double l = model.ElementLength(L, i);
    if (!s.slack) energy += 0.5 * model.axial_stiffness(i) * (s.chord - l) * (s.chord - l) / l;
  });
  return energy;
}

double GravityEnergy(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L) {
  return -GravityForces(model, L).dot(x);  // Σ m_j g z_j: the weights are −m_j g on z only
}

}  // namespace cdpm
