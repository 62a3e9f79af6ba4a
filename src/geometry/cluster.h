// Cluster geometry: a rockfill particle as a patch of cells on a triangular
// lattice, bonded to every neighbour. Pure geometry in SI units, in the
// particle's own frame (origin at the patch centre, unrotated).
#pragma once

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace rc {

using Vec2 = Eigen::Vector2d;

/// Shape of one cell: a regular hexagon (cells tile the particle, faces shared)
/// or a disk (the PFC2D-style disk cluster).
enum class CellShape { hexagon, disk };
bool parseCellShape(std::string_view text, CellShape &out);
const char *toString(CellShape shape);

/// One bond between two adjacent cells of a particle.
struct BondGeometry {
  int cell_a = 0;
  int cell_b = 0;
  Vec2 point_m; ///< bond point, midway between the cell centres
  Vec2 normal;  ///< unit vector from cell_a to cell_b
};

/// A particle's cells and bonds, before any breakage.
struct ClusterGeometry {
  std::string shape_name; ///< "hex61", "a", "b", "c" or "d"
  CellShape cell_shape = CellShape::hexagon;
  double diameter_m = 0.0;    ///< D of the parent 61-cell patch (= 9 k cell spacings)
  double cell_radius_m = 0.0; ///< r: half the centre spacing, D/(18 k); bond width is 2r
  int refinement = 1;         ///< k: cells per k = 1 cell spacing
  std::vector<Vec2> cell_centres_m;
  std::vector<BondGeometry> bonds;

  int cellCount() const { return int(cell_centres_m.size()); }
  /// Area of one cell, m^2 (hexagon 2 sqrt(3) r^2, disk pi r^2).
  double cellArea_m2() const;
  /// Largest distance of a cell's outline from its centre, m: the hexagon's
  /// circumradius 2r/sqrt(3), or the disk's radius.
  double cellExtent_m() const;
  /// Outline of one hexagon cell, counter-clockwise, in the particle frame.
  std::vector<Vec2> hexagonOutline_m(int cell) const;
};

/// Cell radius of a cluster of diameter D: r = D/18 (the 61-cell patch is 9 cells across).
constexpr double cellRadiusForDiameter_m(double diameter_m) {
  return diameter_m / 18.0;
}

/// Names of the cluster shapes: the full 61-cell patch and four angular shapes
/// cut from it (53, 45, 37 and 29 cells) after the paper's Fig. 3.
const std::vector<std::string> &clusterShapeNames();

/// Builds a cluster. diameter_m sets the cell size through the parent patch:
/// r = D/18 (the 61-cell patch is 9 cells across). refinement k > 1 fills the
/// same outline with cells k times smaller, r = D/(18 k): a cell is kept where
/// its centre lies in a cell of the k = 1 shape (on a shared outline, in any of
/// them), about k^2 times the cells. Throws std::invalid_argument for an
/// unknown shape name, a non-positive diameter or a refinement below 1.
ClusterGeometry makeCluster(std::string_view shape_name, double diameter_m,
                            CellShape cell_shape = CellShape::hexagon, int refinement = 1);

} // namespace rc
