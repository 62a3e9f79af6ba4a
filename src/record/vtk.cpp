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

// One PolyData piece: cells are polygons or lines given by their point lists.
struct PolyData {
  std::vector<std::vector<Vec2>> cells;
  std::vector<std::pair<std::string, std::vector<double>>> arrays; ///< one value per cell
};

void writePolyData(const PolyData &data, bool lines, const std::string &path) {
  std::string points, connectivity, offsets;
  int point_count = 0;
  for (const auto &cell : data.cells) {
    for (const Vec2 &p : cell) {
      points += fmt::format("{:.9g} {:.9g} 0\n", p.x(), p.y());
      connectivity += fmt::format("{} ", point_count++);
    }
    offsets += fmt::format("{} ", point_count);
  }
  std::string arrays;
  for (const auto &[name, values] : data.arrays) {
    arrays += fmt::format("<DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">", name);
    for (double v : values) arrays += fmt::format("{:.9g} ", v);
    arrays += "</DataArray>\n";
  }
  const char *kind = lines ? "Lines" : "Polys";
  const std::string xml = fmt::format(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "<PolyData>\n<Piece NumberOfPoints=\"{}\" NumberOf{}=\"{}\">\n"
      "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n{}"
      "</DataArray></Points>\n"
      "<{}><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">{}</DataArray>\n"
      "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">{}</DataArray></{}>\n"
      "<CellData>\n{}</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n",
      point_count, kind, data.cells.size(), points, kind, connectivity, offsets, kind, arrays);
  writeFileAtomic(path, xml);
}

} // namespace

void writeFragmentsVtp(const World &world, const std::string &path) {
  PolyData data;
  std::vector<double> fragment_ids, particle_ids, cell_ids, fragment_cells;
  for (int id : world.aliveFragments()) {
    const Fragment &fragment = world.fragments()[id];
    const ClusterGeometry &geometry = world.particle(fragment.particle).geometry;
    const Pose pose = world.fragmentPose(id);
    for (int cell : fragment.cells) {
      std::vector<Vec2> outline;
      for (const Vec2 &corner : cellOutline(geometry, cell))
        outline.push_back(pose.toWorld(corner));
      data.cells.push_back(std::move(outline));
      fragment_ids.push_back(id);
      particle_ids.push_back(fragment.particle);
      cell_ids.push_back(cell);
      fragment_cells.push_back(double(fragment.cells.size()));
    }
  }
  data.arrays = {{"fragment_id", fragment_ids},
                 {"particle_id", particle_ids},
                 {"cell_id", cell_ids},
                 {"fragment_cells", fragment_cells}};
  writePolyData(data, false, path);
}

void writeLinesVtp(const std::vector<VtkLine> &lines, const std::vector<std::string> &names,
                   const std::string &path) {
  PolyData data;
  for (const std::string &name : names) data.arrays.push_back({name, {}});
  for (const VtkLine &line : lines) {
    data.cells.push_back({line.from_m, line.to_m});
    for (std::size_t k = 0; k < names.size(); ++k)
      data.arrays[k].second.push_back(line.values.at(k));
  }
  writePolyData(data, true, path);
}

} // namespace rc
