#include "contact/min_energy.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>

namespace rc {

namespace {

using Vec2 = Eigen::Vector2d;
using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

double cross(const Vec2 &a, const Vec2 &b) {
  return a.x() * b.y() - a.y() * b.x();
}

// The friction cone in 2D is two half-planes: with u = mu f_n + f_t and
// v = mu f_n - f_t it becomes u, v >= 0, so the problem is a convex QP with
// simple bounds x >= 0. Frictionless contacts keep one variable, f_n.
struct Variables {
  std::vector<int> first; ///< per contact, its first variable
  std::vector<int> count; ///< 1 (frictionless) or 2
  int total = 0;
};

// Scaled problem: minimise q(x) = 1/2 x^T D x + |J x - b|^2 / (2 eps), x >= 0.
struct ScaledQp {
  SparseMatrix energy;      ///< D, block diagonal
  SparseMatrix equilibrium; ///< J
  Eigen::VectorXd rhs;      ///< b
  double softness = 1e-9;   ///< eps

  double objective(const Eigen::VectorXd &x) const {
    const Eigen::VectorXd residual = equilibrium * x - rhs;
    return 0.5 * x.dot(energy * x) + residual.squaredNorm() / (2.0 * softness);
  }
  Eigen::VectorXd gradient(const Eigen::VectorXd &x) const {
    return energy * x + equilibrium.transpose() * (equilibrium * x - rhs) / softness;
  }
};

} // namespace

MinEnergyResult solveMinEnergy(const EnergyProblem &problem, const MinEnergySettings &settings,
                               const std::vector<double> &start_normal,
                               const std::vector<double> &start_tangent) {
  const int contact_count = int(problem.contacts.size());
  MinEnergyResult result;
  result.normal_force_N.assign(contact_count, 0.0);
  result.tangent_force_N.assign(contact_count, 0.0);

  // Reference scales: the largest external load, the mean lever arm and the
  // mean contact stiffness make the scaled problem O(1).
  double length_ref = 0.0, compliance_ref = 0.0;
  for (const EnergyContact &c : problem.contacts) {
    for (int body : {c.body_a, c.body_b})
      if (body >= 0) length_ref += (c.point_m - problem.bodies[body].centre_m).norm();
    compliance_ref += c.normal_compliance_m_per_N;
  }
  length_ref = contact_count ? std::max(length_ref / (2.0 * contact_count), 1e-12) : 1.0;
  compliance_ref = contact_count ? compliance_ref / contact_count : 1.0;
  double force_ref = 0.0;
  for (const EnergyBody &b : problem.bodies)
    force_ref = std::max(
        {force_ref, b.external_force_N.norm(), std::abs(b.external_moment_N_m) / length_ref});
  if (force_ref == 0.0 || contact_count == 0) {
    result.converged = true; // nothing loads the contacts: all forces are zero
    return result;
  }

  Variables vars;
  for (const EnergyContact &c : problem.contacts) {
    vars.first.push_back(vars.total);
    vars.count.push_back(c.friction > 0.0 ? 2 : 1);
    vars.total += vars.count.back();
  }
  // Contact force (f_n, f_t) as a linear map of the contact's variables.
  auto forceMap = [&](int i, int k, double &dfn, double &dft) {
    const double mu = problem.contacts[i].friction;
    if (vars.count[i] == 1) {
      dfn = 1.0;
      dft = 0.0;
    } else {
      dfn = 0.5 / mu;
      dft = k == 0 ? 0.5 : -0.5;
    }
  };

  // Rows: per balanced body, F_x (optional), F_y, M (optional).
  std::vector<int> row_fx(problem.bodies.size(), -1), row_fy(problem.bodies.size(), -1),
      row_m(problem.bodies.size(), -1);
  std::vector<bool> touched(problem.bodies.size(), false);
  for (const EnergyContact &c : problem.contacts)
    for (int body : {c.body_a, c.body_b})
      if (body >= 0) touched[body] = true;
  int rows = 0;
  for (std::size_t k = 0; k < problem.bodies.size(); ++k) {
    if (!touched[k]) continue; // no contact can balance it: its load stays unbalanced
    if (problem.bodies[k].balance_x) row_fx[k] = rows++;
    row_fy[k] = rows++;
    if (problem.bodies[k].balance_moment) row_m[k] = rows++;
  }

  ScaledQp qp;
  qp.softness = settings.equilibrium_softness;
  std::vector<Triplet> energy_entries, equilibrium_entries;
  for (int i = 0; i < contact_count; ++i) {
    const EnergyContact &c = problem.contacts[i];
    const double a = c.normal_compliance_m_per_N / compliance_ref;
    const double b = c.tangent_compliance_m_per_N / compliance_ref;
    const Vec2 tangent(c.normal.y(), -c.normal.x());
    for (int k = 0; k < vars.count[i]; ++k) {
      double dfn_k, dft_k;
      forceMap(i, k, dfn_k, dft_k);
      for (int l = 0; l < vars.count[i]; ++l) {
        double dfn_l, dft_l;
        forceMap(i, l, dfn_l, dft_l);
        energy_entries.emplace_back(vars.first[i] + k, vars.first[i] + l,
                                    a * dfn_k * dfn_l + b * dft_k * dft_l);
      }
      const Vec2 force = dfn_k * c.normal + dft_k * tangent; // on side b, per unit variable
      for (int side = 0; side < 2; ++side) {
        const int body = side == 0 ? c.body_a : c.body_b;
        if (body < 0) continue;
        const double sign = side == 0 ? -1.0 : 1.0;
        const int column = vars.first[i] + k;
        if (row_fx[body] >= 0)
          equilibrium_entries.emplace_back(row_fx[body], column, sign * force.x());
        equilibrium_entries.emplace_back(row_fy[body], column, sign * force.y());
        if (row_m[body] >= 0)
          equilibrium_entries.emplace_back(
              row_m[body], column,
              sign * cross(c.point_m - problem.bodies[body].centre_m, force) / length_ref);
      }
    }
  }
  for (const EnergyCompliance &coupling : problem.couplings) {
    const int n = int(coupling.contact.size());
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double g = coupling.compliance_m_per_N(j, k) * coupling.sign[j] * coupling.sign[k] /
                         compliance_ref;
        if (g == 0.0) continue;
        const int cj = coupling.contact[j], ck = coupling.contact[k];
        for (int vj = 0; vj < vars.count[cj]; ++vj)
          for (int vk = 0; vk < vars.count[ck]; ++vk) {
            double fn_j, ft_j, fn_k, ft_k;
            forceMap(cj, vj, fn_j, ft_j);
            forceMap(ck, vk, fn_k, ft_k);
            const double dj = coupling.component[j] == 0 ? fn_j : ft_j;
            const double dk = coupling.component[k] == 0 ? fn_k : ft_k;
            if (dj != 0.0 && dk != 0.0)
              energy_entries.emplace_back(vars.first[cj] + vj, vars.first[ck] + vk, g * dj * dk);
          }
      }
  }
  qp.energy.resize(vars.total, vars.total);
  qp.energy.setFromTriplets(energy_entries.begin(), energy_entries.end());
  qp.equilibrium.resize(rows, vars.total);
  qp.equilibrium.setFromTriplets(equilibrium_entries.begin(), equilibrium_entries.end());
  qp.rhs = Eigen::VectorXd::Zero(rows);
  for (std::size_t k = 0; k < problem.bodies.size(); ++k) {
    const EnergyBody &body = problem.bodies[k];
    if (row_fx[k] >= 0) qp.rhs[row_fx[k]] = -body.external_force_N.x() / force_ref;
    if (row_fy[k] >= 0) qp.rhs[row_fy[k]] = -body.external_force_N.y() / force_ref;
    if (row_m[k] >= 0) qp.rhs[row_m[k]] = -body.external_moment_N_m / (force_ref * length_ref);
  }

  // Start: the given forces mapped into the cone (any start gives the same answer).
  Eigen::VectorXd x = Eigen::VectorXd::Zero(vars.total);
  if (int(start_normal.size()) == contact_count && int(start_tangent.size()) == contact_count) {
    for (int i = 0; i < contact_count; ++i) {
      const double fn = std::max(0.0, start_normal[i]) / force_ref,
                   ft = start_tangent[i] / force_ref;
      const double mu = problem.contacts[i].friction;
      if (vars.count[i] == 1) {
        x[vars.first[i]] = fn;
      } else {
        x[vars.first[i]] = std::max(0.0, mu * fn + ft);
        x[vars.first[i] + 1] = std::max(0.0, mu * fn - ft);
      }
    }
  }

  // Projected Newton (Bertsekas 1982) for bound constraints: Newton on the
  // free variables, scaled gradient on those held at zero, Armijo search
  // along the projection arc. Converges in a few iterations once the set of
  // open and sliding contacts is found.
  const Eigen::VectorXd diagonal = [&] {
    Eigen::VectorXd d = qp.energy.diagonal();
    for (int k = 0; k < qp.equilibrium.outerSize(); ++k)
      for (SparseMatrix::InnerIterator it(qp.equilibrium, k); it; ++it)
        d[it.col()] += it.value() * it.value() / qp.softness;
    return d;
  }();
  for (result.iterations = 0; result.iterations < settings.max_iterations; ++result.iterations) {
    const Eigen::VectorXd g = qp.gradient(x);
    Eigen::VectorXd projected(vars.total);
    for (int i = 0; i < vars.total; ++i)
      projected[i] = x[i] - std::max(0.0, x[i] - g[i] / diagonal[i]);
    const double stationarity = projected.lpNorm<Eigen::Infinity>();
    if (stationarity <= settings.tolerance) {
      result.converged = true;
      break;
    }
    const double active_threshold = std::min(1e-3, stationarity);
    std::vector<int> free_index(vars.total, -1), free_vars;
    for (int i = 0; i < vars.total; ++i)
      if (!(x[i] <= active_threshold && g[i] > 0.0)) {
        free_index[i] = int(free_vars.size());
        free_vars.push_back(i);
      }
    // Newton step on the free variables through the quasi-definite system
    // [D_FF J_F^T; J_F -eps I] [d; y] = [-g_F; 0], better conditioned than
    // D + J^T J / eps itself.
    Eigen::VectorXd step = Eigen::VectorXd::Zero(vars.total);
    for (int i = 0; i < vars.total; ++i)
      if (free_index[i] < 0) step[i] = -g[i] / diagonal[i];
    if (!free_vars.empty()) {
      const int nf = int(free_vars.size());
      std::vector<Triplet> kkt;
      for (int k = 0; k < qp.energy.outerSize(); ++k)
        for (SparseMatrix::InnerIterator it(qp.energy, k); it; ++it)
          if (free_index[it.row()] >= 0 && free_index[it.col()] >= 0)
            kkt.emplace_back(free_index[it.row()], free_index[it.col()], it.value());
      for (int k = 0; k < qp.equilibrium.outerSize(); ++k)
        for (SparseMatrix::InnerIterator it(qp.equilibrium, k); it; ++it)
          if (free_index[it.col()] >= 0) {
            kkt.emplace_back(nf + int(it.row()), free_index[it.col()], it.value());
            kkt.emplace_back(free_index[it.col()], nf + int(it.row()), it.value());
          }
      for (int r = 0; r < rows; ++r) kkt.emplace_back(nf + r, nf + r, -qp.softness);
      SparseMatrix system(nf + rows, nf + rows);
      system.setFromTriplets(kkt.begin(), kkt.end());
      Eigen::SimplicialLDLT<SparseMatrix> solver(system);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nf + rows);
      for (int k = 0; k < nf; ++k) rhs[k] = -g[free_vars[k]];
      const Eigen::VectorXd solution = solver.solve(rhs);
      if (solver.info() != Eigen::Success) break;
      for (int k = 0; k < nf; ++k) step[free_vars[k]] = solution[k];
    }
    const double q0 = qp.objective(x);
    double alpha = 1.0;
    Eigen::VectorXd trial = x;
    bool accepted = false;
    for (int tries = 0; tries < 60; ++tries, alpha *= 0.5) {
      trial = (x + alpha * step).cwiseMax(0.0);
      double predicted = 0.0;
      for (int i = 0; i < vars.total; ++i)
        predicted += free_index[i] >= 0 ? -alpha * g[i] * step[i] : g[i] * (x[i] - trial[i]);
      if (q0 - qp.objective(trial) >= 1e-4 * predicted) {
        accepted = true;
        break;
      }
    }
    if (!accepted) { // no further decrease in double precision: as converged as it gets
      result.converged = stationarity <= 1e3 * settings.tolerance;
      break;
    }
    x = trial;
  }

  // Back to forces, and the statistics a caller reports.
  for (int i = 0; i < contact_count; ++i) {
    double fn = 0.0, ft = 0.0;
    for (int k = 0; k < vars.count[i]; ++k) {
      double dfn, dft;
      forceMap(i, k, dfn, dft);
      fn += dfn * x[vars.first[i] + k];
      ft += dft * x[vars.first[i] + k];
    }
    result.normal_force_N[i] = fn * force_ref;
    result.tangent_force_N[i] = ft * force_ref;
    if (fn <= 0.0)
      ++result.contacts_open;
    else if (vars.count[i] == 2 && std::min(x[vars.first[i]], x[vars.first[i] + 1]) <= 0.0)
      ++result.contacts_on_cone;
  }
  const Eigen::VectorXd residual = qp.equilibrium * x - qp.rhs;
  result.equilibrium_residual = rows ? residual.lpNorm<Eigen::Infinity>() : 0.0;
  for (std::size_t k = 0; k < problem.bodies.size(); ++k)
    if (!touched[k] && problem.bodies[k].external_force_N.norm() > 0.0)
      result.equilibrium_residual = std::max(result.equilibrium_residual,
                                             problem.bodies[k].external_force_N.norm() / force_ref);
  return result;
}

} // namespace rc
