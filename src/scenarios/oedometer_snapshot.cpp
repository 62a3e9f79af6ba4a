// Snapshots of an oedometer run: fragments, bonds and contact force chains as
// VTK files with their run.pvd collection, and as per-snapshot tables.
#include "scenarios/oedometer_run.h"

#include "record/snapshot_tables.h"
#include "record/vtk.h"

#include <fmt/format.h>

#include <filesystem>

namespace rc::detail {

// Fragments, and once loaded, bonds (K_e / K_c, state) and contact force
// chains: as tables (def_.tables_dir/name/) and as VTK files (vtk_dir).
void OedometerTest::snapshot(const std::string &vtk_dir, const std::string &name, double time_s) {
  const bool loaded = !(last_cracks_.empty() && last_contacts_.empty());
  if (!def_.tables_dir.empty()) {
    const std::filesystem::path dir = std::filesystem::path(def_.tables_dir) / name;
    std::filesystem::create_directories(dir);
    writeFragmentsCsv(fragmentRecords(*world_), def_.sieve_size, (dir / "fragments.csv").string());
    if (loaded)
      writeBondsCsv(bondRecords(*world_, last_cracks_), def_.crack.toughness_Pa_sqrt_m,
                    (dir / "bonds.csv").string());
  }
  if (vtk_dir.empty()) return;
  const std::filesystem::path dir(vtk_dir);
  const double step = snapshots_written_++; // ParaView's time index: snapshots in order
  const std::string label = fmt::format("{}: creep time {:.6g} s", name, time_s);
  writeFragmentsVtp(*world_, (dir / (name + ".vtp")).string());
  pvd_.add(step, 0, name + ".vtp", label);
  if (loaded) {
    std::vector<VtkLine> bonds;
    for (const CrackEvaluation &c : last_cracks_) {
      const Pose pose = world_->fragmentPose(c.fragment);
      const ClusterGeometry &g = world_->particle(c.particle).geometry;
      const BondGeometry &b = g.bonds[c.bond];
      bonds.push_back({pose.toWorld(g.cell_centres_m[b.cell_a]),
                       pose.toWorld(g.cell_centres_m[b.cell_b]),
                       {c.mts.equivalent_Pa_sqrt_m / def_.crack.toughness_Pa_sqrt_m,
                        double(int(c.state)), c.normal_stress_Pa, double(c.particle)}});
    }
    writeLinesVtp(bonds, {"Ke_over_Kc", "state", "sigma_n_Pa", "particle_id"},
                  (dir / (name + "_bonds.vtp")).string());
    std::vector<VtkLine> chains;
    auto centreOf = [&](const BodyRef &ref, const Vec2 &point) {
      return ref.fragment >= 0 ? world_->fragmentCentre_m(ref.fragment) : point;
    };
    for (const ContactPoint &c : last_contacts_)
      chains.push_back({centreOf(c.a, c.point_m),
                        centreOf(c.b, c.point_m),
                        {c.normal_force_N, c.tangent_force_N}});
    writeLinesVtp(chains, {"normal_force_N_per_m", "tangent_force_N_per_m"},
                  (dir / (name + "_contacts.vtp")).string());
    pvd_.add(step, 1, name + "_bonds.vtp", label);
    pvd_.add(step, 2, name + "_contacts.vtp", label);
  }
  pvd_.write((dir / "run.pvd").string()); // after every snapshot: valid if the run stops
}

void OedometerTest::periodicSnapshot(const std::string &vtk_dir, double time_s) {
  const int events = int(result_.failures.size());
  if (def_.vtk_every_events <= 0 || events < next_snapshot_events_) return;
  snapshot(vtk_dir, fmt::format("event_{:06d}", events), time_s);
  next_snapshot_events_ = events + def_.vtk_every_events;
}

} // namespace rc::detail
