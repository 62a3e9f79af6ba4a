#include "geometry/cluster.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rc {

namespace {

// Row masks of the hexagonal 61-cell patch, top row (lattice row +4) first;
// row k has 9 - |4 - k| cells. '#' keeps a cell. The four cut shapes are
// angular particles with 53, 45, 37 and 29 cells in which every cell keeps at
// least three neighbours, so that no cell hangs on a single bond.
struct ShapeMask {
  const char *name;
  const char *rows[9];
};

constexpr ShapeMask kShapes[] = {
    {"hex61",
     {"#####", "######", "#######", "########", "#########", "########", "#######", "######",
      "#####"}},
    {"a",
     {"#####", "######", "#######", ".#######", ".########", ".#######", ".######", "..####",
      "..###"}},
    {"b",
     {"#####", "######", "######.", "######..", "######...", "#####...", "#####..", "####..",
      ".##.."}},
    {"c",
     {".....", "...###", "..#####", "..######", ".########", "########", "#######", "......",
      "....."}},
    {"d",
     {"...##", "..####", ".######", ".######.", "..#####..", "...####.", "....##.", "......",
      "....."}},
};

const ShapeMask *findShape(std::string_view name) {
  for (const ShapeMask &shape : kShapes)
    if (name == shape.name) return &shape;
  return nullptr;
}

} // namespace

bool parseCellShape(std::string_view text, CellShape &out) {
  if (text == "hexagon")
    out = CellShape::hexagon;
  else if (text == "disk")
    out = CellShape::disk;
  else
    return false;
  return true;
}

const char *toString(CellShape shape) {
  return shape == CellShape::disk ? "disk" : "hexagon";
}

const std::vector<std::string> &clusterShapeNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const ShapeMask &shape : kShapes) list.emplace_back(shape.name);
    return list;
  }();
  return names;
}

double ClusterGeometry::cellArea_m2() const {
  const double r = cell_radius_m;
  return cell_shape == CellShape::disk ? std::numbers::pi * r * r : 2.0 * std::sqrt(3.0) * r * r;
}

double ClusterGeometry::cellExtent_m() const {
  return cell_shape == CellShape::disk ? cell_radius_m : 2.0 * cell_radius_m / std::sqrt(3.0);
}

std::vector<Vec2> ClusterGeometry::hexagonOutline_m(int cell) const {
  // Faces face the six neighbours (0, 60, ... deg), so vertices sit at 30 + 60 k
  // deg on the circumradius 2r/sqrt(3).
  const double circumradius = 2.0 * cell_radius_m / std::sqrt(3.0);
  std::vector<Vec2> outline;
  for (int k = 0; k < 6; ++k) {
    const double angle = std::numbers::pi / 6.0 + k * std::numbers::pi / 3.0;
    outline.push_back(cell_centres_m[cell] + circumradius * Vec2(std::cos(angle), std::sin(angle)));
  }
  return outline;
}

ClusterGeometry makeCluster(std::string_view shape_name, double diameter_m, CellShape cell_shape,
                            int refinement) {
  const ShapeMask *shape = findShape(shape_name);
  if (!shape)
    throw std::invalid_argument("unknown cluster shape '" + std::string(shape_name) + "'");
  if (!(diameter_m > 0.0) || !std::isfinite(diameter_m))
    throw std::invalid_argument("cluster diameter must be positive and finite (m)");
  if (refinement < 1) throw std::invalid_argument("cluster refinement must be 1 or more");

  ClusterGeometry cluster;
  cluster.shape_name = shape->name;
  cluster.cell_shape = cell_shape;
  cluster.diameter_m = diameter_m;
  cluster.refinement = refinement;
  cluster.cell_radius_m = cellRadiusForDiameter_m(diameter_m) / refinement;
  const double spacing = 2.0 * cluster.cell_radius_m;

  // Axial lattice coordinates (q, row) of the k = 1 shape's cells.
  std::vector<std::pair<int, int>> coarse;
  for (int k = 0; k < 9; ++k) {
    const int row = 4 - k;
    const int q_min = std::max(-4, -4 - row);
    for (int i = 0; shape->rows[k][i] != '\0'; ++i)
      if (shape->rows[k][i] == '#') coarse.emplace_back(q_min + i, row);
  }
  // A coarse cell is the Voronoi cell of its lattice site, so a fine centre
  // lies in a kept cell when a kept site is among its nearest coarse sites.
  auto inShape = [&](double x, double y) { // in coarse spacings
    double nearest = 1e300;
    bool kept = false;
    const double row_f = y * 2.0 / std::sqrt(3.0);
    const double q_f = x - 0.5 * row_f;
    for (int row = int(std::floor(row_f)) - 1; row <= int(std::floor(row_f)) + 2; ++row)
      for (int q = int(std::floor(q_f)) - 1; q <= int(std::floor(q_f)) + 2; ++q) {
        const double dx = x - (q + 0.5 * row), dy = y - row * std::sqrt(3.0) / 2.0;
        const double d2 = dx * dx + dy * dy;
        const bool in_mask =
            std::find(coarse.begin(), coarse.end(), std::pair{q, row}) != coarse.end();
        if (d2 < nearest - 1e-9) {
          nearest = d2;
          kept = in_mask;
        } else if (d2 < nearest + 1e-9) {
          kept = kept || in_mask;
        }
      }
    return kept;
  };
  const int extent = 5 * refinement; // fine rows and columns covering the 9-across patch
  std::vector<std::pair<int, int>> lattice;
  for (int row = extent; row >= -extent; --row)
    for (int q = -2 * extent; q <= 2 * extent; ++q) {
      const double x = (q + 0.5 * row) / refinement, y = row * std::sqrt(3.0) / 2.0 / refinement;
      if (!inShape(x, y)) continue;
      lattice.emplace_back(q, row);
      cluster.cell_centres_m.emplace_back(spacing * (q + 0.5 * row),
                                          spacing * row * std::sqrt(3.0) / 2.0);
    }

  // Neighbours differ by one of three lattice steps; each pair once.
  constexpr int kSteps[3][2] = {{1, 0}, {0, 1}, {-1, 1}};
  for (int a = 0; a < int(lattice.size()); ++a) {
    for (const auto &step : kSteps) {
      const std::pair<int, int> target{lattice[a].first + step[0], lattice[a].second + step[1]};
      for (int b = 0; b < int(lattice.size()); ++b) {
        if (lattice[b] != target) continue;
        BondGeometry bond;
        bond.cell_a = a;
        bond.cell_b = b;
        bond.point_m = 0.5 * (cluster.cell_centres_m[a] + cluster.cell_centres_m[b]);
        bond.normal = (cluster.cell_centres_m[b] - cluster.cell_centres_m[a]).normalized();
        cluster.bonds.push_back(bond);
      }
    }
  }
  return cluster;
}

} // namespace rc
