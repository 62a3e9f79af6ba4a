// Elastic bond network of one fragment: rigid cells joined at their bond points
// by normal and shear springs (PFC's contact bond). Gives each bond's force
// under the contact forces on the fragment, which Box2D's rigid contacts load
// but cannot split between redundant bonds themselves (DESIGN.md).
#pragma once

#include "geometry/cluster.h"

#include <Eigen/SparseCholesky>

#include <vector>

namespace rc {

/// Bond spring stiffnesses per unit thickness. Paper: 1.5e8 (crushing), 7e8 (creep).
struct BondStiffness {
  double normal_N_per_m = 1.5e8; ///< kn
  double shear_N_per_m = 1.5e8;  ///< ks
};

/// A force on one cell, applied at a point; particle frame, N per m thickness.
struct CellLoad {
  int cell = 0; ///< index into the particle's cells
  Vec2 force_N; ///< force on the cell
  Vec2 point_m; ///< where it acts
};

/// Force carried by one bond. Normal > 0 is tension; shear is signed along the
/// bond's tangent t = (n_y, -n_x), positive when cell_b slides along +t
/// relative to cell_a.
struct BondForce {
  double normal_N = 0.0;
  double shear_N = 0.0;
};

/// The network of one fragment. Built (and factorized) once per topology; reuse
/// it for every load case until a bond of the fragment breaks.
class BondNetwork {
public:
  /// cells: the fragment's cell indices; bonds: indices into cluster.bonds, each
  /// joining two of those cells; the cells must be connected by them.
  BondNetwork(const ClusterGeometry &cluster, std::vector<int> cells, std::vector<int> bonds,
              BondStiffness stiffness);

  /// Bond forces, in the order of bonds(). Loads that do not balance (a fragment
  /// still accelerating) are balanced by inertia relief: the rigid-body
  /// acceleration field of the fragment, applied as body force on the cells.
  std::vector<BondForce> solve(const std::vector<CellLoad> &loads) const;

  /// Compliance of the network between load points, m/N: entry (i, j) is the
  /// displacement along unit load i under unit load j (directions and points
  /// in the particle frame). Exact for self-equilibrated combinations of the
  /// loads, which is how the contact-force solve uses it.
  Eigen::MatrixXd compliance(const std::vector<CellLoad> &unit_loads) const;

  /// Complementary energy of the bonds for these forces, J per m thickness.
  double energy_J(const std::vector<BondForce> &forces) const;

  const std::vector<int> &cells() const { return cells_; }
  const std::vector<int> &bonds() const { return bonds_; }
  /// How many times a stiffness matrix was factorized (1 per topology).
  int factorizationCount() const { return factorizations_; }

private:
  Eigen::VectorXd loadVector(const std::vector<CellLoad> &loads) const;

  const ClusterGeometry *cluster_;
  std::vector<int> cells_;
  std::vector<int> bonds_;
  std::vector<int> local_index_; ///< particle cell -> local index, -1 outside
  BondStiffness stiffness_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
  int factorizations_ = 0;
};

} // namespace rc
