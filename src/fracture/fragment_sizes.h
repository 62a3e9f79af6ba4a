// Sizes of fragments as a sieve sees them. In 2D a fragment has no unique
// sieve size: the equivalent-circle diameter sqrt(4 A / pi) measures its
// area, the minimum Feret width (narrowest caliper opening over all
// directions) is the smallest square hole it passes through lying flat.
#pragma once

#include "analysis/psd.h"
#include "geometry/cluster.h"
#include "world/world.h"

#include <string_view>
#include <vector>

namespace rc {

/// Which 2D size a sieve uses.
enum class SieveSize { equivalent_diameter, min_feret };
bool parseSieveSize(std::string_view text, SieveSize &out);
const char *toString(SieveSize size);

/// Minimum Feret width of a point set, m: the smallest distance between two
/// parallel lines enclosing every point, plus `thickness_m` (2r for disks
/// given by their centres). Exact: taken over the convex hull's edge directions.
double minFeretWidth_m(std::vector<Vec2> points, double thickness_m = 0.0);

/// One alive fragment at a snapshot (per metre thickness).
struct FragmentRecord {
  int fragment = 0;
  int particle = 0;
  int cells = 0;
  double area_m2 = 0.0;
  double equivalent_diameter_m = 0.0; ///< sqrt(4 A / pi)
  double min_feret_m = 0.0;           ///< narrowest caliper width of its cells' outline
  double mass_kg = 0.0;               ///< per m thickness
  Vec2 centroid_m;                    ///< world frame
  double sieveSize_m(SieveSize size) const {
    return size == SieveSize::min_feret ? min_feret_m : equivalent_diameter_m;
  }
};

/// Every alive fragment of the world, in fragment id order.
std::vector<FragmentRecord> fragmentRecords(const World &world);

/// The records as sieved pieces (size by the chosen measure, mass by area).
std::vector<SizedPiece> sievedPieces(const std::vector<FragmentRecord> &records, SieveSize size);

/// Minimum Feret width of a set of cells of one particle (particle frame).
double cellsMinFeret_m(const ClusterGeometry &geometry, const std::vector<int> &cells);

} // namespace rc
