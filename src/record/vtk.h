// VTK XML PolyData (.vtp) snapshots that ParaView opens. Coordinates in metres.
#pragma once

#include "world/world.h"

#include <string>
#include <vector>

namespace rc {

/// Writes every alive fragment of the world: one polygon per cell (disk cells
/// as 16-gons) with fragment, particle and cell ids and the fragment's cell
/// count (fragment_cells) as cell data.
void writeFragmentsVtp(const World &world, const std::string &path);

/// A segment with one value per named array (bonds, contact force chains).
struct VtkLine {
  Vec2 from_m, to_m;
  std::vector<double> values;
};

/// Writes segments with their values as cell data arrays named `names`.
void writeLinesVtp(const std::vector<VtkLine> &lines, const std::vector<std::string> &names,
                   const std::string &path);

} // namespace rc
