#include "scenarios/specimen.h"

#include "record/files.h"
#include "units/input_error.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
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

// A saved specimen that cannot be: cracks longer than their particle, cells
// outside the box (0 <= x <= W, 0 <= y <= the platen), particles overlapping
// by more than a quarter of a cell spacing. fail throws.
void checkSpecimenContents(const std::vector<PlacedParticle> &particles, double width_m,
                           double top_platen_y_m,
                           const std::function<void(const std::string &)> &fail) {
  struct Placed {
    std::vector<Vec2> cells_m; // world frame
    Vec2 centre_m;
    double radius_m, cell_radius_m;
  };
  std::vector<Placed> placed;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const ClusterGeometry &g = particles[i].particle.geometry;
    for (double a : particles[i].particle.crack_half_length_m)
      if (!(a >= 0.0 && a <= 0.5 * g.diameter_m)) // l = 2a <= A D with A <= 1
        fail(fmt::format("particle {}: crack half-length {:g} m is not in 0 to D/2 = {:g} m", i, a,
                         0.5 * g.diameter_m));
    Placed p;
    Vec2 centroid;
    p.radius_m = boundingRadius_m(g, centroid);
    p.centre_m = particles[i].pose.toWorld(centroid);
    p.cell_radius_m = g.cell_radius_m;
    for (const Vec2 &c : g.cell_centres_m) {
      const Vec2 w = particles[i].pose.toWorld(c);
      if (!(w.x() >= 0.0 && w.x() <= width_m && w.y() >= 0.0 && w.y() <= top_platen_y_m))
        fail(fmt::format("particle {} at ({:g}, {:g}) m lies outside the specimen box (0 to {:g} "
                         "m wide, 0 to {:g} m high)",
                         i, p.centre_m.x(), p.centre_m.y(), width_m, top_platen_y_m));
      p.cells_m.push_back(w);
    }
    placed.push_back(std::move(p));
  }
  for (std::size_t i = 0; i < placed.size(); ++i)
    for (std::size_t k = i + 1; k < placed.size(); ++k) {
      const Placed &a = placed[i], &b = placed[k];
      if ((a.centre_m - b.centre_m).norm() >= a.radius_m + b.radius_m) continue;
      // Touching cells are r_a + r_b apart (face to face) or more.
      const double closest = 0.75 * (a.cell_radius_m + b.cell_radius_m);
      for (const Vec2 &ca : a.cells_m)
        for (const Vec2 &cb : b.cells_m)
          if ((ca - cb).squaredNorm() < closest * closest)
            fail(fmt::format("particles {} and {} overlap (cells {:g} m apart, touching cells "
                             "are {:g} m apart)",
                             i, k, (ca - cb).norm(), a.cell_radius_m + b.cell_radius_m));
    }
}

} // namespace

void checkSpecimenPlausible(const OedometerDef &def, const std::string &grading_file,
                            std::int64_t max_cells) {
  if (!def.specimen_in.empty()) return; // the specimen file is checked as it is read
  const double d_max = gradingMaxSize_m(def.grading);
  for (const auto &[key, size] :
       {std::pair{"sample.width_m", def.width_m}, std::pair{"sample.height_m", def.height_m}})
    if (size < kMinGrainsAcross * d_max)
      throw ScenarioError(
          fmt::format("key '{}' = {:g} m: the specimen must be at least {:g} largest grains "
                      "across, {:g} m (d_max = {:g} m in {})",
                      key, size, kMinGrainsAcross, kMinGrainsAcross * d_max, d_max, grading_file));
  const double unit_cell_area = makeCluster("hex61", 1.0, def.cell_shape).cellArea_m2();
  const double cells = expectedCellCount(
      def.grading, (1.0 - def.target_porosity) * def.width_m * def.height_m, unit_cell_area);
  if (cells > double(max_cells))
    throw ScenarioError(fmt::format(
        "{} (key 'sample.grading_csv'): the grading from {:g} m would make about {:.3g} cells in "
        "this specimen, more than sample.max_cells = {} (memory and time: raise it if meant)",
        grading_file, def.grading.size_m.front(), cells, max_cells));
}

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

std::vector<PlacedParticle> readSpecimen(const OedometerDef &def, double &region_height_m,
                                         bool *same_cells) {
  const std::string &path = def.specimen_in;
  std::string text;
  try {
    text = readInputFile(path, "specimen file", std::uint64_t(1) << 30);
  } catch (const ScenarioError &error) {
    throw ScenarioError(std::string(error.what()) + " (key 'sample.specimen_in')");
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception &e) {
    throw ScenarioError(fmt::format("{} (key 'sample.specimen_in'): not JSON: {}", path, e.what()));
  }
  return specimenParticles(def, j, path + " (key 'sample.specimen_in')", region_height_m,
                           same_cells);
}

std::vector<PlacedParticle> specimenParticles(const OedometerDef &def, const nlohmann::json &j,
                                              const std::string &source, double &region_height_m,
                                              bool *same_cells) {
  auto fail = [&](const std::string &what) {
    throw ScenarioError(fmt::format("{}: {}", source, what));
  };
  // Another cell shape is allowed: the same particles (shape, size, pose,
  // cracks) with disk instead of hexagon cells, or back, re-settled.
  const double platen_gap_m = kPlatenStartGap_m * def.lengthScale();
  std::vector<PlacedParticle> particles;
  try {
    if (!j.is_object() || j.value("format", "") != "rockcreep-specimen")
      fail("not a rockcreep specimen (format)");
    if (!j.contains("version") || j["version"] != kSpecimenVersion)
      fail(fmt::format("unknown version {} (this program reads version {})",
                       j.contains("version") ? j["version"].dump() : "(none)", kSpecimenVersion));
    const double width_m = j.at("width_m").get<double>();
    if (!(std::abs(width_m - def.width_m) <= 1e-12))
      fail(fmt::format("specimen width {} m differs from sample.width_m = {} m", width_m,
                       def.width_m));
    region_height_m = j.at("top_platen_y_m").get<double>() - platen_gap_m;
    if (same_cells) *same_cells = j.value("cell_shape", "") == toString(def.cell_shape);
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
      if (position.size() != 2) fail("a particle's position_m is not [x, y] in m");
      particles.push_back({std::move(particle),
                           Pose{Vec2(position[0], position[1]), p.at("angle_rad").get<double>()}});
    }
  } catch (const nlohmann::json::exception &e) {
    fail(std::string("malformed: ") + e.what());
  } catch (const std::invalid_argument &e) {
    fail(e.what());
  }
  if (particles.empty()) fail("no particles");
  checkSpecimenContents(particles, def.width_m, region_height_m + platen_gap_m, fail);
  return particles;
}

nlohmann::json specimenJson(const World &world, double width_m, CellShape cell_shape,
                            double top_platen_y_m) {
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
  return {{"format", "rockcreep-specimen"},
          {"version", kSpecimenVersion},
          {"width_m", width_m},
          {"cell_shape", toString(cell_shape)},
          {"top_platen_y_m", top_platen_y_m},
          {"particles", particles}};
}

void scaleSpecimen(nlohmann::json &specimen, double factor) {
  specimen["width_m"] = factor * specimen["width_m"].get<double>();
  specimen["top_platen_y_m"] = factor * specimen["top_platen_y_m"].get<double>();
  for (nlohmann::json &p : specimen["particles"]) {
    p["diameter_m"] = factor * p["diameter_m"].get<double>();
    for (nlohmann::json &x : p["position_m"]) x = factor * x.get<double>();
    for (nlohmann::json &a : p["crack_half_length_m"]) a = factor * a.get<double>();
  }
}

void writeSpecimen(const World &world, const std::string &path, double width_m,
                   CellShape cell_shape, double top_platen_y_m) {
  writeJson(path, specimenJson(world, width_m, cell_shape, top_platen_y_m));
}

} // namespace rc
