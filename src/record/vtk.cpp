#include "record/vtk.h"

#include "record/files.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace rc {

namespace {

std::vector<Vec2> cellOutline(const ClusterGeometry &geometry, int cell) {
  if (geometry.cell_shape == CellShape::hexagon) return geometry.hexagonOutline_m(cell);
  std::vector<Vec2> outline;
  constexpr int kSides = 16;
  for (int k = 0; k < kSides; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / kSides;
    outline.push_back(geometry.cell_centres_m[cell] +
                      geometry.cell_radius_m * Vec2(std::cos(angle), std::sin(angle)));
  }
  return outline;
}

} // namespace

void writeFragmentsVtp(const World &world, const std::string &path) {
  std::string points, connectivity, offsets, fragment_ids, particle_ids, cell_ids;
  int point_count = 0, polygon_count = 0;
  for (int id : world.aliveFragments()) {
    const Fragment &fragment = world.fragments()[id];
    const ClusterGeometry &geometry = world.particle(fragment.particle).geometry;
    const Pose pose = world.fragmentPose(id);
    for (int cell : fragment.cells) {
      for (const Vec2 &corner : cellOutline(geometry, cell)) {
        const Vec2 p = pose.toWorld(corner);
        points += fmt::format("{:.9g} {:.9g} 0\n", p.x(), p.y());
        connectivity += fmt::format("{} ", point_count++);
      }
      offsets += fmt::format("{} ", point_count);
      fragment_ids += fmt::format("{} ", id);
      particle_ids += fmt::format("{} ", fragment.particle);
      cell_ids += fmt::format("{} ", cell);
      ++polygon_count;
    }
  }
  std::string xml = fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "<PolyData>\n<Piece NumberOfPoints=\"{}\" NumberOfPolys=\"{}\">\n"
      "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n{}"
      "</DataArray></Points>\n"
      "<Polys><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">{}</DataArray>\n"
      "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">{}</DataArray></Polys>\n"
      "<CellData Scalars=\"fragment_id\">\n"
      "<DataArray type=\"Int32\" Name=\"fragment_id\" format=\"ascii\">{}</DataArray>\n"
      "<DataArray type=\"Int32\" Name=\"particle_id\" format=\"ascii\">{}</DataArray>\n"
      "<DataArray type=\"Int32\" Name=\"cell_id\" format=\"ascii\">{}</DataArray>\n"
      "</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n",
      point_count, polygon_count, points, connectivity, offsets, fragment_ids, particle_ids,
      cell_ids);
  writeFileAtomic(path, xml);
}

} // namespace rc
