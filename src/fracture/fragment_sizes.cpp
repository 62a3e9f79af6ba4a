#include "fracture/fragment_sizes.h"

#include <algorithm>
#include <cmath>

namespace rc {

bool parseSieveSize(std::string_view text, SieveSize &out) {
  if (text == "equivalent_diameter")
    out = SieveSize::equivalent_diameter;
  else if (text == "min_feret")
    out = SieveSize::min_feret;
  else
    return false;
  return true;
}

const char *toString(SieveSize size) {
  return size == SieveSize::min_feret ? "min_feret" : "equivalent_diameter";
}

namespace {

double cross(const Vec2 &o, const Vec2 &a, const Vec2 &b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain; counter-clockwise, no repeated end point.
std::vector<Vec2> convexHull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(), [](const Vec2 &a, const Vec2 &b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  std::size_t k = 0;
  for (const Vec2 &p : points) { // lower chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) { // upper chain
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

} // namespace

double minFeretWidth_m(std::vector<Vec2> points, double thickness_m) {
  const std::vector<Vec2> hull = convexHull(std::move(points));
  if (hull.size() < 3) {
    // A point or a segment: zero width across it.
    return thickness_m;
  }
  // The narrowest caliper lies flush with a hull edge: for each edge, the
  // farthest hull point from its line is the width in that direction.
  double width = INFINITY;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 &a = hull[i], &b = hull[(i + 1) % hull.size()];
    const double length = (b - a).norm();
    if (length == 0.0) continue;
    double farthest = 0.0;
    for (const Vec2 &p : hull) farthest = std::max(farthest, cross(a, b, p) / length);
    width = std::min(width, farthest);
  }
  return width + thickness_m;
}

double cellsMinFeret_m(const ClusterGeometry &geometry, const std::vector<int> &cells) {
  std::vector<Vec2> points;
  if (geometry.cell_shape == CellShape::disk) {
    for (int cell : cells) points.push_back(geometry.cell_centres_m[cell]);
    return minFeretWidth_m(std::move(points), 2.0 * geometry.cell_radius_m);
  }
  for (int cell : cells)
    for (const Vec2 &v : geometry.hexagonOutline_m(cell)) points.push_back(v);
  return minFeretWidth_m(std::move(points));
}

std::vector<FragmentRecord> fragmentRecords(const World &world) {
  std::vector<FragmentRecord> records;
  for (int id : world.aliveFragments()) {
    const Fragment &f = world.fragments()[id];
    const ClusterGeometry &g = world.particle(f.particle).geometry;
    FragmentRecord r;
    r.fragment = id;
    r.particle = f.particle;
    r.cells = int(f.cells.size());
    r.area_m2 = g.cellArea_m2() * r.cells;
    r.equivalent_diameter_m = equivalentDiameter_m(r.area_m2);
    r.min_feret_m = cellsMinFeret_m(g, f.cells);
    r.mass_kg = world.fragmentMass_kg(id);
    r.centroid_m = world.fragmentCentre_m(id);
    records.push_back(r);
  }
  return records;
}

std::vector<SizedPiece> sievedPieces(const std::vector<FragmentRecord> &records, SieveSize size) {
  std::vector<SizedPiece> pieces;
  for (const FragmentRecord &r : records) pieces.push_back({r.sieveSize_m(size), r.area_m2});
  return pieces;
}

} // namespace rc
