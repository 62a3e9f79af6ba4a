// Splitting a fragment along a failed crack's line: pure topology on the
// particle's cell and bond graph (no Box2D). The world turns the pieces into
// bodies.
#pragma once

#include "geometry/cluster.h"

#include <vector>

namespace rc {

/// The line a failed crack cuts along: through the bond point, along the crack
/// plane (the bond's tangent t = (n_y, -n_x)) turned by the MTS kink angle.
struct CrackLine {
  Vec2 point_m;
  Vec2 direction; ///< unit
};
CrackLine crackLine(const BondGeometry &bond, double kink_angle_rad);

/// One connected piece of a fragment.
struct FragmentPiece {
  std::vector<int> cells;
  std::vector<int> bonds;
};

/// Result of cutting a fragment: the bonds removed (those whose cells lie on
/// opposite sides of the line) and the connected pieces that remain.
struct SplitResult {
  std::vector<int> removed_bonds;
  std::vector<FragmentPiece> pieces; ///< largest first; ties by lowest cell index
};

/// Cuts the fragment (cells, intact bonds) along the line. A cell whose centre
/// lies on the line counts to the left side.
SplitResult splitAlongLine(const ClusterGeometry &cluster, const std::vector<int> &cells,
                           const std::vector<int> &bonds, const CrackLine &line);

/// Connected components of the cells under the bonds (same ordering as above).
std::vector<FragmentPiece> connectedPieces(const ClusterGeometry &cluster,
                                           const std::vector<int> &cells,
                                           const std::vector<int> &bonds);

/// Breakage pattern of one cut: a vertex chip (local) when the smallest piece
/// holds at most local_fraction of the parent's cells, otherwise a split (global).
enum class BreakagePattern { local, global };
const char *toString(BreakagePattern pattern);
BreakagePattern classifyBreakage(const SplitResult &split, int parent_cells, double local_fraction);

} // namespace rc
