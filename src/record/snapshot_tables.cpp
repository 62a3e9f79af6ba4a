#include "record/snapshot_tables.h"

#include "record/csv_read.h"
#include "record/files.h"

#include <numbers>

namespace rc {

void writeFragmentsCsv(const std::vector<FragmentRecord> &records, SieveSize sieve,
                       const std::string &path) {
  CsvTable table({"fragment", "particle", "cells", "area_m2", "equivalent_diameter_m",
                  "min_feret_m", "sieve_size_m", "mass_kg_per_m", "centroid_x_m", "centroid_y_m"});
  for (const FragmentRecord &r : records)
    table.row()
        .add(r.fragment)
        .add(r.particle)
        .add(r.cells)
        .add(r.area_m2)
        .add(r.equivalent_diameter_m)
        .add(r.min_feret_m)
        .add(r.sieveSize_m(sieve))
        .add(r.mass_kg)
        .add(r.centroid_m.x())
        .add(r.centroid_m.y());
  table.write(path);
}

std::vector<FragmentRecord> readFragmentsCsv(const std::string &path) {
  const CsvData table = readCsv(path);
  const int fragment = table.column("fragment"), particle = table.column("particle"),
            cells = table.column("cells"), area = table.column("area_m2"),
            equivalent = table.column("equivalent_diameter_m"), feret = table.column("min_feret_m"),
            mass = table.column("mass_kg_per_m"), x = table.column("centroid_x_m"),
            y = table.column("centroid_y_m");
  std::vector<FragmentRecord> records;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    FragmentRecord r;
    r.fragment = int(table.number(i, fragment));
    r.particle = int(table.number(i, particle));
    r.cells = int(table.number(i, cells));
    r.area_m2 = table.number(i, area);
    r.equivalent_diameter_m = table.number(i, equivalent);
    r.min_feret_m = table.number(i, feret);
    r.mass_kg = table.number(i, mass);
    r.centroid_m = Vec2(table.number(i, x), table.number(i, y));
    records.push_back(r);
  }
  return records;
}

std::vector<BondRecord> bondRecords(const World &world,
                                    const std::vector<CrackEvaluation> &cracks) {
  std::vector<BondRecord> records;
  for (const CrackEvaluation &c : cracks) {
    const Pose pose = world.fragmentPose(c.fragment);
    const ClusterGeometry &g = world.particle(c.particle).geometry;
    const BondGeometry &b = g.bonds[c.bond];
    const double width_m = 2.0 * g.cell_radius_m; // Eq. 6: sigma = F / 2r
    records.push_back({c.bond, c.particle, c.fragment, b.cell_a, b.cell_b, pose.toWorld(b.point_m),
                       pose.rotateToWorld(b.normal), c.normal_stress_Pa * width_m,
                       c.shear_stress_Pa * width_m, c});
  }
  return records;
}

void writeBondsCsv(const std::vector<BondRecord> &bonds, double toughness_Pa_sqrt_m,
                   const std::string &path) {
  CsvTable table({"bond", "particle", "fragment", "cell_a", "cell_b", "x_m", "y_m", "normal_x",
                  "normal_y", "F_n_N_per_m", "F_s_N_per_m", "sigma_n_Pa", "tau_Pa", "half_length_m",
                  "K_I_Pa_sqrt_m", "K_II_Pa_sqrt_m", "theta0_deg", "Ke_over_Kc", "state"});
  for (const BondRecord &r : bonds) {
    const CrackEvaluation &c = r.crack;
    table.row()
        .add(r.bond)
        .add(r.particle)
        .add(r.fragment)
        .add(r.cell_a)
        .add(r.cell_b)
        .add(r.point_m.x())
        .add(r.point_m.y())
        .add(r.normal.x())
        .add(r.normal.y())
        .add(r.normal_force_N)
        .add(r.shear_force_N)
        .add(c.normal_stress_Pa)
        .add(c.shear_stress_Pa)
        .add(c.half_length_m)
        .add(c.k.mode_I)
        .add(c.k.mode_II)
        .add(c.mts.kink_angle_rad * 180.0 / std::numbers::pi)
        .add(c.mts.equivalent_Pa_sqrt_m / toughness_Pa_sqrt_m)
        .add(std::string(toString(c.state)));
  }
  table.write(path);
}

} // namespace rc
