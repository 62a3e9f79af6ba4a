#include "scenarios/specimen.h"

#include "record/files.h"
#include "units/input_error.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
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

// Circles in the box 0 <= x <= W, y >= 0, binned in square cells (rows added
// as the column grows): the neighbour queries of both placements.
class CircleGrid {
public:
  CircleGrid(double width_m, double cell_m)
      : width_(width_m), cell_(cell_m > 0.0 ? cell_m : width_m),
        columns_(std::max(1, int(std::ceil(width_m / cell_)))) {}

  void add(Vec2 centre, double radius) {
    const int row = rowOf(centre.y());
    if (row >= rows()) cells_.resize(std::size_t(row + 1) * columns_);
    cells_[std::size_t(row) * columns_ + columnOf(centre.x())].push_back(int(circles_.size()));
    circles_.push_back({centre, radius});
    max_radius_ = std::max(max_radius_, radius);
  }

  // Whether a circle there overlaps an added one: the all-pairs test, on neighbours.
  bool overlaps(Vec2 centre, double radius) const {
    bool hit = false;
    forEachNear(centre, radius + max_radius_, [&](int k) {
      const Circle &q = circles_[k];
      hit = hit || (q.centre - centre).squaredNorm() < (q.radius + radius) * (q.radius + radius);
    });
    return hit;
  }

  // Where a circle of radius r dropped at x comes to rest: it falls until it
  // touches a circle or the bottom, then rolls down over the circles it
  // touches (steepest descent) until it rests on two on either side of its
  // centre, on one and a wall, or on the bottom.
  Vec2 deposit(double x, double r) const {
    constexpr double kHalfPi = 0.5 * std::numbers::pi;
    constexpr double kAngleTolerance = 1e-9; // rad
    Vec2 c(x, std::numeric_limits<double>::infinity());
    int pivot = fall(c, r, -1);
    bool stuck = false; // the last move went nowhere
    for (int move = 0; pivot >= 0 && move < 100000; ++move) {
      const Vec2 p = circles_[pivot].centre;
      const double R = circles_[pivot].radius + r;
      const double s = c.x() >= p.x() ? 1.0 : -1.0; // away from the pivot's top
      // Angles about the pivot from its vertical, positive in the direction of motion.
      auto at = [&](double phi) -> Vec2 { return p + R * Vec2(s * std::sin(phi), std::cos(phi)); };
      const double phi = std::atan2(s * (c.x() - p.x()), c.y() - p.y());
      if (phi >= kHalfPi) { // past the pivot's equator: falls free of it
        pivot = fall(c, r, pivot);
        stuck = false;
        continue;
      }
      double end = kHalfPi;
      int event = -1; // -1 the equator, -2 a wall or the bottom, else a circle
      const double bound = s > 0.0 ? width_ - r : r;
      const double sin_wall = s * (bound - p.x()) / R;
      if (sin_wall <= 1.0) {
        const double phi_wall = std::max(phi, std::asin(std::max(sin_wall, -1.0)));
        if (phi_wall < end) end = phi_wall, event = -2;
      }
      if (r > p.y()) {
        const double phi_floor = std::max(phi, std::acos(std::min((r - p.y()) / R, 1.0)));
        if (phi_floor < end) end = phi_floor, event = -2;
      }
      forEachNear(p, R + r + max_radius_, [&](int k) {
        if (k == pivot) return;
        const Vec2 q = circles_[k].centre;
        const double Rk = circles_[k].radius + r;
        const double d = (q - p).norm();
        if (d >= R + Rk || d <= std::abs(R - Rk)) return;
        // The arc of the pivot's circle inside k's: centred on k's direction.
        const double mid = std::atan2(s * (q.x() - p.x()), q.y() - p.y());
        const double half =
            std::acos(std::clamp((R * R + d * d - Rk * Rk) / (2 * R * d), -1.0, 1.0));
        for (double shift : {-2.0 * std::numbers::pi, 0.0, 2.0 * std::numbers::pi}) {
          const double lo = mid + shift - half, hi = mid + shift + half;
          if (hi <= phi + kAngleTolerance || lo > end) continue;
          const double hit = std::max(lo, phi);
          if (hit < end || (hit == end && event == -1)) end = hit, event = k;
        }
      });
      const bool moved = end > phi + kAngleTolerance;
      c = at(end);
      if (event == -1) continue; // at the equator: falls next
      if (event == -2) break;
      const double qx = circles_[event].centre.x();
      if ((qx - c.x()) * (p.x() - c.x()) < 0.0) break; // supported on either side
      if (!moved && stuck) break;                      // wedged between the two
      stuck = !moved;
      pivot = event;
    }
    return c;
  }

private:
  struct Circle {
    Vec2 centre;
    double radius;
  };
  int rows() const { return int(cells_.size() / columns_); }
  int rowOf(double y) const { return std::max(0, int(std::floor(y / cell_))); }
  int columnOf(double x) const { return std::clamp(int(std::floor(x / cell_)), 0, columns_ - 1); }

  template <class F> void forEachNear(Vec2 centre, double reach, F &&f) const {
    const int c0 = columnOf(centre.x() - reach), c1 = columnOf(centre.x() + reach);
    const int r0 = rowOf(centre.y() - reach), r1 = std::min(rowOf(centre.y() + reach), rows() - 1);
    for (int row = r0; row <= r1; ++row)
      for (int column = c0; column <= c1; ++column)
        for (int k : cells_[std::size_t(row) * columns_ + column]) f(k);
  }

  // Straight down from c to the first circle touched (its index; c moved to
  // the contact) or to the bottom (-1), passing the circle `from`.
  int fall(Vec2 &c, double r, int from) const {
    double best = r; // the bottom
    int hit = -1;
    const int c0 = columnOf(c.x() - r - max_radius_), c1 = columnOf(c.x() + r + max_radius_);
    const int top = std::isfinite(c.y()) ? std::min(rowOf(c.y()), rows() - 1) : rows() - 1;
    for (int row = top; row >= 0; --row) {
      if ((row + 1) * cell_ + r + max_radius_ < best) break; // nothing lower reaches above best
      for (int column = c0; column <= c1; ++column)
        for (int k : cells_[std::size_t(row) * columns_ + column]) {
          if (k == from) continue;
          const Circle &q = circles_[k];
          const double reach = q.radius + r, dx = c.x() - q.centre.x();
          if (std::abs(dx) >= reach) continue;
          const double y = q.centre.y() + std::sqrt(reach * reach - dx * dx);
          if (y > best && y <= c.y()) best = y, hit = k;
        }
    }
    c.y() = best;
    return hit;
  }

  double width_, cell_;
  int columns_;
  std::vector<std::vector<int>> cells_;
  std::vector<Circle> circles_;
  double max_radius_ = 0.0;
};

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
  // The largest bounding radius sizes the grid's cells (only its speed); a cluster's bounding
  // circle scales with its diameter.
  double max_radius = 0.0;
  for (const std::string &shape : def.shapes) {
    Vec2 centroid;
    max_radius =
        std::max(max_radius, boundingRadius_m(makeCluster(shape, 1.0, def.cell_shape), centroid));
  }
  max_radius *= drawn.empty() ? 0.0 : drawn.front().diameter_m;
  const double W = def.width_m;
  CircleGrid grid(W, 2.0 * max_radius);
  std::vector<PlacedParticle> particles;

  // Ballistic: in random order (largest first would sort the column by
  // size), each circle dropped at a random x and rolled down. Random
  // sequential: largest first, anywhere free in a tall loose region.
  // Either way each particle's cracks, angle and place are drawn in that order.
  const bool ballistic = def.placement == Placement::ballistic;
  if (ballistic)
    for (std::size_t i = drawn.size(); i > 1; --i) std::swap(drawn[i - 1], drawn[rng.below(i)]);
  double region_height = solid / (W * kLooseSolidFraction), top = 0.0;
  for (const GradedParticle &graded : drawn) {
    Particle particle = makeParticle(makeCluster(graded.shape, graded.diameter_m, def.cell_shape),
                                     def.crack, rng.get());
    Vec2 centroid;
    const double radius = boundingRadius_m(particle.geometry, centroid);
    const double angle = 2.0 * std::numbers::pi * rng.uniform();
    Vec2 centre;
    if (ballistic) {
      centre = grid.deposit(radius + std::max(0.0, W - 2 * radius) * rng.uniform(), radius);
      top = std::max(top, centre.y() + radius);
    } else {
      for (int attempt = 0;; ++attempt) {
        if (attempt > 0 && attempt % 400 == 0) region_height *= 1.1;
        centre = Vec2(radius + (W - 2 * radius) * rng.uniform(),
                      radius + (region_height - 2 * radius) * rng.uniform());
        if (!grid.overlaps(centre, radius)) break;
      }
    }
    grid.add(centre, radius);
    // Pose: the cell centroid goes to the chosen centre.
    Pose pose{Vec2::Zero(), angle};
    pose.position_m = centre - pose.rotateToWorld(centroid);
    particles.push_back({std::move(particle), pose});
  }
  region_height_m = ballistic ? top : region_height;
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
