#include "scenarios/specimen.h"

#include "record/files.h"
#include "units/input_error.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>

namespace rc {

namespace {

// Largest distance of the particle's outline from its cell centroid.
double boundingRadius_m(const ClusterGeometry &g, Vec2 &centroid) {
  centroid = Vec2::Zero();
  for (const Vec2 &c : g.cell_centres_m) centroid += c;
  centroid /= g.cellCount();
  double radius = 0.0;
  for (const Vec2 &c : g.cell_centres_m)
    radius = std::max(radius, (c - centroid).norm() + g.cellExtent_m());
  return radius;
}

} // namespace

std::vector<PlacedParticle> drawSpecimen(const OedometerDef &def, Rng &rng,
                                         double &region_height_m) {
  // Particles that fill (1 - n) W H by the grading, largest placed first.
  std::map<std::string, int> cells_of;
  for (const std::string &shape : def.shapes)
    cells_of[shape] = makeCluster(shape, 1.0, def.cell_shape).cellCount();
  const double unit_cell_area =
      makeCluster("hex61", 1.0, def.cell_shape).cellArea_m2(); // for D = 1 m
  const double target_solid_m2 = (1.0 - def.target_porosity) * def.width_m * def.height_m;
  std::vector<GradedParticle> drawn = drawGradedParticles(
      def.grading, target_solid_m2, def.shapes,
      [&](const std::string &shape, double d) { return cells_of[shape] * unit_cell_area * d * d; },
      rng.get());
  std::stable_sort(drawn.begin(), drawn.end(),
                   [](const auto &a, const auto &b) { return a.diameter_m > b.diameter_m; });
  double solid = 0.0;
  for (const GradedParticle &p : drawn)
    solid += cells_of[p.shape] * unit_cell_area * p.diameter_m * p.diameter_m;

  // Random sequential placement of bounding circles in a tall, loose region.
  const double W = def.width_m;
  double region_height = solid / (W * 0.25);
  struct Placed {
    Vec2 centre;
    double radius;
  };
  std::vector<Placed> placed;
  std::vector<PlacedParticle> particles;
  for (const GradedParticle &graded : drawn) {
    Particle particle = makeParticle(makeCluster(graded.shape, graded.diameter_m, def.cell_shape),
                                     def.crack, rng.get());
    Vec2 centroid;
    const double radius = boundingRadius_m(particle.geometry, centroid);
    const double angle = 2.0 * std::numbers::pi * rng.uniform();
    Vec2 centre;
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 400 == 0) region_height *= 1.1;
      centre = Vec2(radius + (W - 2 * radius) * rng.uniform(),
                    radius + (region_height - 2 * radius) * rng.uniform());
      bool free = true;
      for (const Placed &q : placed)
        if ((q.centre - centre).squaredNorm() < (q.radius + radius) * (q.radius + radius)) {
          free = false;
          break;
        }
      if (free) break;
    }
    placed.push_back({centre, radius});
    // Pose: the cell centroid goes to the chosen centre.
    Pose pose{Vec2::Zero(), angle};
    pose.position_m = centre - pose.rotateToWorld(centroid);
    particles.push_back({std::move(particle), pose});
  }
  region_height_m = region_height;
  return particles;
}

std::vector<PlacedParticle> readSpecimen(const OedometerDef &def, double &region_height_m) {
  const std::string &path = def.specimen_in;
  auto fail = [&](const std::string &what) {
    throw ScenarioError(fmt::format("{} (key 'sample.specimen_in'): {}", path, what));
  };
  std::ifstream in(path);
  if (!in) fail("cannot open the specimen file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception &e) {
    fail(std::string("not JSON: ") + e.what());
  }
  if (j.value("format", "") != "rockcreep-specimen") fail("not a rockcreep specimen (format)");
  if (std::abs(j.value("width_m", 0.0) - def.width_m) > 1e-12)
    fail(fmt::format("specimen width {} m differs from sample.width_m = {} m",
                     j.value("width_m", 0.0), def.width_m));
  // Another cell shape is allowed: the same particles (shape, size, pose,
  // cracks) with disk instead of hexagon cells, or back, re-settled.
  std::vector<PlacedParticle> particles;
  try {
    region_height_m = j.at("top_platen_y_m").get<double>() - 1e-3; // the platen starts 1 mm above
    for (const auto &p : j.at("particles")) {
      ClusterGeometry geometry = makeCluster(p.at("shape").get<std::string>(),
                                             p.at("diameter_m").get<double>(), def.cell_shape);
      Particle particle;
      particle.crack_half_length_m = p.at("crack_half_length_m").get<std::vector<double>>();
      if (particle.crack_half_length_m.size() != geometry.bonds.size())
        fail("a particle's crack list does not match its bonds");
      particle.bond_intact.assign(geometry.bonds.size(), 1);
      particle.geometry = std::move(geometry);
      const auto position = p.at("position_m").get<std::vector<double>>();
      particles.push_back({std::move(particle), Pose{Vec2(position.at(0), position.at(1)),
                                                     p.at("angle_rad").get<double>()}});
    }
  } catch (const nlohmann::json::exception &e) {
    fail(std::string("malformed: ") + e.what());
  } catch (const std::invalid_argument &e) {
    fail(e.what());
  }
  if (particles.empty()) fail("no particles");
  return particles;
}

void writeSpecimen(const World &world, const std::string &path, double width_m,
                   CellShape cell_shape, double top_platen_y_m) {
  nlohmann::json particles = nlohmann::json::array();
  for (int id : world.aliveFragments()) { // one fragment per particle: no breakage yet
    const Fragment &f = world.fragments()[id];
    const Particle &p = world.particle(f.particle);
    const Pose pose = world.fragmentPose(id);
    particles.push_back({{"shape", p.geometry.shape_name},
                         {"diameter_m", p.geometry.diameter_m},
                         {"position_m", {pose.position_m.x(), pose.position_m.y()}},
                         {"angle_rad", pose.angle_rad},
                         {"crack_half_length_m", p.crack_half_length_m}});
  }
  writeJson(path, {{"format", "rockcreep-specimen"},
                   {"version", 1},
                   {"width_m", width_m},
                   {"cell_shape", toString(cell_shape)},
                   {"top_platen_y_m", top_platen_y_m},
                   {"particles", particles}});
}

} // namespace rc
