#include "fracture/split.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rc {

CrackLine crackLine(const BondGeometry &bond, double kink_angle_rad) {
  const Vec2 tangent(bond.normal.y(), -bond.normal.x());
  const double c = std::cos(kink_angle_rad), s = std::sin(kink_angle_rad);
  return {bond.point_m, Vec2(c * tangent.x() - s * tangent.y(), s * tangent.x() + c * tangent.y())};
}

std::vector<FragmentPiece> connectedPieces(const ClusterGeometry &cluster,
                                           const std::vector<int> &cells,
                                           const std::vector<int> &bonds) {
  // Union-find over the particle's cell indices.
  std::vector<int> parent(cluster.cellCount());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  for (int b : bonds) {
    const int ra = root(cluster.bonds[b].cell_a), rb = root(cluster.bonds[b].cell_b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  std::vector<int> piece_of(cluster.cellCount(), -1);
  std::vector<FragmentPiece> pieces;
  std::vector<int> sorted_cells = cells;
  std::sort(sorted_cells.begin(), sorted_cells.end());
  for (int c : sorted_cells) {
    const int r = root(c);
    if (piece_of[r] < 0) {
      piece_of[r] = int(pieces.size());
      pieces.emplace_back();
    }
    pieces[piece_of[r]].cells.push_back(c);
  }
  for (int b : bonds) pieces[piece_of[root(cluster.bonds[b].cell_a)]].bonds.push_back(b);
  std::stable_sort(pieces.begin(), pieces.end(),
                   [](const FragmentPiece &x, const FragmentPiece &y) {
                     return x.cells.size() > y.cells.size();
                   });
  return pieces;
}

SplitResult splitAlongLine(const ClusterGeometry &cluster, const std::vector<int> &cells,
                           const std::vector<int> &bonds, const CrackLine &line) {
  auto leftSide = [&](int cell) {
    const Vec2 offset = cluster.cell_centres_m[cell] - line.point_m;
    return line.direction.x() * offset.y() - line.direction.y() * offset.x() >= 0.0;
  };
  SplitResult result;
  std::vector<int> kept;
  for (int b : bonds) {
    const BondGeometry &bond = cluster.bonds[b];
    (leftSide(bond.cell_a) == leftSide(bond.cell_b) ? kept : result.removed_bonds).push_back(b);
  }
  result.pieces = connectedPieces(cluster, cells, kept);
  return result;
}

const char *toString(BreakagePattern pattern) {
  return pattern == BreakagePattern::local ? "local" : "global";
}

BreakagePattern classifyBreakage(const SplitResult &split, int parent_cells,
                                 double local_fraction) {
  if (split.pieces.size() < 2) return BreakagePattern::local;
  const double smallest = double(split.pieces.back().cells.size());
  return smallest <= local_fraction * parent_cells ? BreakagePattern::local
                                                   : BreakagePattern::global;
}

} // namespace rc
