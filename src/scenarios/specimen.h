// Oedometer specimens before the test: particles drawn by the grading and
// placed at random in a loose region above the bottom platen, and a prepared
// (deposited) specimen saved to or read from a specimen file (JSON), so several
// stress levels can start from the same one.
#pragma once

#include "fracture/particle.h"
#include "geometry/cluster.h"
#include "scenarios/oedometer.h"
#include "units/random.h"
#include "world/world.h"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace rc {

/// A particle and where it goes in the world.
struct PlacedParticle {
  Particle particle;
  Pose pose;
};

/// The version of the specimen file format this program writes and reads.
constexpr int kSpecimenVersion = 1;
/// The top platen starts this far above the particles, at unit scale (times
/// OedometerDef::copy_scale in a scaled copy).
constexpr double kPlatenStartGap_m = 1e-3;
/// A specimen must be at least this many largest grains (d_max) wide and high.
constexpr double kMinGrainsAcross = 3.0;

/// Checks before any work that def's specimen makes sense with its grading
/// (unless it comes from def.specimen_in): sample.width_m and height_m at
/// least kMinGrainsAcross d_max, and the grading's expected cell count at most
/// max_cells. Throws ScenarioError naming the key, the value and grading_file.
void checkSpecimenPlausible(const OedometerDef &def, const std::string &grading_file,
                            std::int64_t max_cells);

/// Solid fraction of the random sequential placement's region (its height is
/// the solid area over W times this); the ballistic deposition starts with
/// the motion a fall from that height would end with.
constexpr double kLooseSolidFraction = 0.25;

/// Draws particles that fill (1 - n) W H by def.grading and def.shapes, each
/// with its virtual cracks, and places them without overlap of their bounding
/// circles in 0 <= x <= W, y >= 0 (m) by def.placement: Placement::ballistic
/// drops them in random order onto the ones below (a column near its
/// deposited height), Placement::random_sequential places them largest first
/// at random in a tall loose region. region_height_m receives the top of the
/// region they occupy (m). Uses rng in a fixed order: same seed, same specimen.
std::vector<PlacedParticle> drawSpecimen(const OedometerDef &def, Rng &rng,
                                         double &region_height_m);

/// Reads the specimen file def.specimen_in (cells of def.cell_shape, which may
/// differ from the saved one; the width must equal def.width_m); every bond
/// intact. region_height_m receives the saved top platen height less
/// kPlatenStartGap_m; same_cells, if given, whether the saved cells are of
/// def.cell_shape (then the particles are the saved run's prepared state, at rest).
/// Throws ScenarioError naming the file and the key 'sample.specimen_in' for
/// another format or version, and for impossible contents: a crack longer than
/// its particle (half-length outside 0 to D/2), a particle outside the box
/// (0 <= x <= W, 0 <= y <= the platen), particles overlapping by more than a
/// quarter of a cell spacing.
std::vector<PlacedParticle> readSpecimen(const OedometerDef &def, double &region_height_m,
                                         bool *same_cells = nullptr);
/// readSpecimen's reading and checks on a specimen already parsed; source
/// names it in the errors.
std::vector<PlacedParticle> specimenParticles(const OedometerDef &def,
                                              const nlohmann::json &specimen,
                                              const std::string &source, double &region_height_m,
                                              bool *same_cells = nullptr);

/// A prepared specimen as the specimen file holds it (writeSpecimen's contents).
nlohmann::json specimenJson(const World &world, double width_m, CellShape cell_shape,
                            double top_platen_y_m);
/// Every length of a specimen times factor: the width, the platen's height,
/// positions, diameters and crack half-lengths (angles and shapes unchanged).
void scaleSpecimen(nlohmann::json &specimen, double factor);

/// Writes a prepared specimen to path: every particle's shape, size, pose and
/// cracks (one fragment per particle: no breakage yet), the specimen width,
/// the cell shape and the height of the top platen's lower face.
void writeSpecimen(const World &world, const std::string &path, double width_m,
                   CellShape cell_shape, double top_platen_y_m);

} // namespace rc
