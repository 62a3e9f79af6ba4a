#include "bonds/bond_network.h"

#include <Eigen/SparseCore>

#include <array>
#include <cmath>
#include <stdexcept>

namespace rc {

namespace {

// Cell DOFs are (u_x, u_y, w = r theta): scaling the rotation by the cell
// radius keeps all three in metres and the matrix well conditioned.
constexpr int kDofsPerCell = 3;
// Bending stiffness of a bond relative to kn (2r)^2 (see the constructor).
constexpr double kRelativeBendingStiffness = 1e-6;

Vec2 perp(const Vec2 &v) {
  return {-v.y(), v.x()};
}
Vec2 bondTangent(const Vec2 &normal) {
  return {normal.y(), -normal.x()};
}

// Relative displacement of cell_b against cell_a at the bond point, projected
// on a direction, as coefficients of the 6 DOFs (a then b).
std::array<double, 6> relativeDisplacementRow(const ClusterGeometry &cluster,
                                              const BondGeometry &bond, const Vec2 &direction) {
  const double r = cluster.cell_radius_m;
  const Vec2 arm_a = bond.point_m - cluster.cell_centres_m[bond.cell_a];
  const Vec2 arm_b = bond.point_m - cluster.cell_centres_m[bond.cell_b];
  return {-direction.x(), -direction.y(), -direction.dot(perp(arm_a)) / r,
          direction.x(),  direction.y(),  direction.dot(perp(arm_b)) / r};
}

double cellPolarInertiaPerMass_m2(const ClusterGeometry &cluster) {
  const double r = cluster.cell_radius_m;
  if (cluster.cell_shape == CellShape::disk) return 0.5 * r * r;
  const double circumradius = 2.0 * r / std::sqrt(3.0);
  return 5.0 / 12.0 * circumradius * circumradius; // regular hexagon
}

} // namespace

BondNetwork::BondNetwork(const ClusterGeometry &cluster, std::vector<int> cells,
                         std::vector<int> bonds, BondStiffness stiffness)
    : cluster_(&cluster), cells_(std::move(cells)), bonds_(std::move(bonds)),
      local_index_(cluster.cellCount(), -1), stiffness_(stiffness) {
  for (int i = 0; i < int(cells_.size()); ++i) local_index_[cells_[i]] = i;
  if (cells_.size() < 2) return; // a single cell has no bonds to solve

  // The first cell is held fixed: with balanced loads the bond forces do not
  // depend on which cell removes the rigid-body modes.
  const int dofs = kDofsPerCell * (int(cells_.size()) - 1);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(bonds_.size() * 2 * 36);
  for (int bond_id : bonds_) {
    const BondGeometry &bond = cluster.bonds[bond_id];
    const int la = local_index_[bond.cell_a], lb = local_index_[bond.cell_b];
    if (la < 0 || lb < 0) throw std::invalid_argument("bond joins a cell outside the fragment");
    const int dof[6] = {kDofsPerCell * (la - 1),     kDofsPerCell * (la - 1) + 1,
                        kDofsPerCell * (la - 1) + 2, kDofsPerCell * (lb - 1),
                        kDofsPerCell * (lb - 1) + 1, kDofsPerCell * (lb - 1) + 2};
    // A cell hanging on one bond could spin about the bond point (a contact
    // bond carries no moment): a bending spring 1e-6 of kn (2r)^2 removes that
    // mechanism without taking a measurable share of any load path.
    const double rotation_stiffness = kRelativeBendingStiffness * stiffness_.normal_N_per_m;
    const std::array<double, 6> rotation_row = {0, 0, -0.5, 0, 0, 0.5}; // (w_b - w_a) / 2r
    const std::pair<std::array<double, 6>, double> rows[3] = {
        {relativeDisplacementRow(cluster, bond, bond.normal), stiffness_.normal_N_per_m},
        {relativeDisplacementRow(cluster, bond, bondTangent(bond.normal)),
         stiffness_.shear_N_per_m},
        {rotation_row, rotation_stiffness}};
    for (const auto &[row, k] : rows) {
      for (int i = 0; i < 6; ++i) {
        if (dof[i] < 0) continue;
        for (int j = 0; j < 6; ++j)
          if (dof[j] >= 0) entries.emplace_back(dof[i], dof[j], k * row[i] * row[j]);
      }
    }
  }
  Eigen::SparseMatrix<double> stiffness_matrix(dofs, dofs);
  stiffness_matrix.setFromTriplets(entries.begin(), entries.end());
  solver_.compute(stiffness_matrix);
  ++factorizations_;
  if (solver_.info() != Eigen::Success)
    throw std::runtime_error("bond network is singular: fragment cells are not connected");
}

std::vector<BondForce> BondNetwork::solve(const std::vector<CellLoad> &loads) const {
  std::vector<BondForce> forces(bonds_.size());
  if (cells_.size() < 2) return forces;
  const ClusterGeometry &cluster = *cluster_;
  const double r = cluster.cell_radius_m;
  const int cell_count = int(cells_.size());

  // Net force and moment about the centroid (equal cell masses).
  Vec2 centroid = Vec2::Zero();
  for (int cell : cells_) centroid += cluster.cell_centres_m[cell];
  centroid /= cell_count;
  Vec2 net_force = Vec2::Zero();
  double net_moment = 0.0;
  for (const CellLoad &load : loads) {
    net_force += load.force_N;
    const Vec2 arm = load.point_m - centroid;
    net_moment += arm.x() * load.force_N.y() - arm.y() * load.force_N.x();
  }
  // Inertia relief: per unit cell mass, a(x) = a0 + alpha x perp(x - c).
  const double inertia_per_mass = cellPolarInertiaPerMass_m2(cluster);
  double polar = cell_count * inertia_per_mass;
  for (int cell : cells_) polar += (cluster.cell_centres_m[cell] - centroid).squaredNorm();
  const Vec2 accel0 = net_force / cell_count;
  const double alpha = net_moment / polar;

  std::vector<CellLoad> relieved = loads;
  for (int local = 0; local < cell_count; ++local) {
    const Vec2 centre = cluster.cell_centres_m[cells_[local]];
    const Vec2 body_force = -(accel0 + alpha * perp(centre - centroid));
    relieved.push_back({cells_[local], body_force, centre});
    // The cell's own rotational inertia: a couple, as two opposite forces r apart.
    const double couple = -alpha * inertia_per_mass;
    relieved.push_back({cells_[local], Vec2(0.0, couple / r), centre + Vec2(r, 0.0)});
    relieved.push_back({cells_[local], Vec2(0.0, -couple / r), centre});
  }
  const Eigen::VectorXd rhs = loadVector(relieved);

  const Eigen::VectorXd displacement = solver_.solve(rhs);
  auto dofValue = [&](int local, int k) {
    return local == 0 ? 0.0 : displacement[kDofsPerCell * (local - 1) + k];
  };
  for (std::size_t i = 0; i < bonds_.size(); ++i) {
    const BondGeometry &bond = cluster.bonds[bonds_[i]];
    const int la = local_index_[bond.cell_a], lb = local_index_[bond.cell_b];
    const double u[6] = {dofValue(la, 0), dofValue(la, 1), dofValue(la, 2),
                         dofValue(lb, 0), dofValue(lb, 1), dofValue(lb, 2)};
    auto project = [&](const Vec2 &direction) {
      const auto row = relativeDisplacementRow(cluster, bond, direction);
      double value = 0.0;
      for (int k = 0; k < 6; ++k) value += row[k] * u[k];
      return value;
    };
    forces[i].normal_N = stiffness_.normal_N_per_m * project(bond.normal);
    forces[i].shear_N = stiffness_.shear_N_per_m * project(bondTangent(bond.normal));
  }
  return forces;
}

Eigen::VectorXd BondNetwork::loadVector(const std::vector<CellLoad> &loads) const {
  const ClusterGeometry &cluster = *cluster_;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(kDofsPerCell * (int(cells_.size()) - 1));
  for (const CellLoad &load : loads) {
    const int local = local_index_.at(load.cell);
    if (local < 0) throw std::invalid_argument("load on a cell outside the fragment");
    if (local == 0) continue; // the held cell takes it
    const Vec2 arm = load.point_m - cluster.cell_centres_m[load.cell];
    const int base = kDofsPerCell * (local - 1);
    rhs[base] += load.force_N.x();
    rhs[base + 1] += load.force_N.y();
    rhs[base + 2] +=
        (arm.x() * load.force_N.y() - arm.y() * load.force_N.x()) / cluster.cell_radius_m;
  }
  return rhs;
}

Eigen::MatrixXd BondNetwork::compliance(const std::vector<CellLoad> &unit_loads) const {
  const int n = int(unit_loads.size());
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero(n, n);
  if (cells_.size() < 2 || n == 0) return result;
  Eigen::MatrixXd columns(kDofsPerCell * (int(cells_.size()) - 1), n);
  for (int j = 0; j < n; ++j) columns.col(j) = loadVector({unit_loads[j]});
  return columns.transpose() * solver_.solve(columns);
}

double BondNetwork::energy_J(const std::vector<BondForce> &forces) const {
  double energy = 0.0;
  for (const BondForce &f : forces)
    energy += 0.5 * (f.normal_N * f.normal_N / stiffness_.normal_N_per_m +
                     f.shear_N * f.shear_N / stiffness_.shear_N_per_m);
  return energy;
}

} // namespace rc
