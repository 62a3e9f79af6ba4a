#include "geometry/cluster.h"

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

ClusterGeometry makeCluster(std::string_view shape_name, double diameter_m, CellShape cell_shape) {
  const ShapeMask *shape = findShape(shape_name);
  if (!shape)
    throw std::invalid_argument("unknown cluster shape '" + std::string(shape_name) + "'");
  if (!(diameter_m > 0.0) || !std::isfinite(diameter_m))
    throw std::invalid_argument("cluster diameter must be positive and finite (m)");

  ClusterGeometry cluster;
  cluster.shape_name = shape->name;
  cluster.cell_shape = cell_shape;
  cluster.diameter_m = diameter_m;
  cluster.cell_radius_m = cellRadiusForDiameter_m(diameter_m);
  const double spacing = 2.0 * cluster.cell_radius_m;

  // Axial lattice coordinates (q, row): centre = spacing (q + row/2, row sqrt(3)/2).
  std::vector<std::pair<int, int>> lattice;
  for (int k = 0; k < 9; ++k) {
    const int row = 4 - k;
    const int q_min = std::max(-4, -4 - row);
    for (int i = 0; shape->rows[k][i] != '\0'; ++i) {
      if (shape->rows[k][i] != '#') continue;
      const int q = q_min + i;
      lattice.emplace_back(q, row);
      cluster.cell_centres_m.emplace_back(spacing * (q + 0.5 * row),
                                          spacing * row * std::sqrt(3.0) / 2.0);
    }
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
