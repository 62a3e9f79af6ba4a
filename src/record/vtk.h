// VTK XML PolyData (.vtp) snapshots that ParaView opens: one polygon per cell
// with fragment, particle and cell ids as cell data. Coordinates in metres.
#pragma once

#include "world/world.h"

#include <string>

namespace rc {

/// Writes every alive fragment of the world (disk cells as 16-gons).
void writeFragmentsVtp(const World &world, const std::string &path);

} // namespace rc
