#include "fracture/breakage.h"

#include <algorithm>

namespace rc {

std::vector<CrackEvaluation> evaluateCracks(const World &world,
                                            const std::vector<FragmentBondForces> &bond_forces,
                                            const CrackParams &params, double force_factor) {
  std::vector<CrackEvaluation> cracks;
  for (const FragmentBondForces &fragment : bond_forces) {
    const int particle_id = world.fragments()[fragment.fragment].particle;
    const Particle &particle = world.particle(particle_id);
    const double width_m = 2.0 * particle.geometry.cell_radius_m; // Eq. 6: sigma = F / 2r
    for (std::size_t i = 0; i < fragment.bonds.size(); ++i) {
      const int bond = fragment.bonds[i];
      const double half_length = particle.crack_half_length_m[bond];
      if (half_length <= 0.0) continue;
      CrackEvaluation crack;
      crack.fragment = fragment.fragment;
      crack.particle = particle_id;
      crack.bond = bond;
      crack.half_length_m = half_length;
      crack.normal_stress_Pa = force_factor * fragment.forces[i].normal_N / width_m;
      crack.shear_stress_Pa = force_factor * fragment.forces[i].shear_N / width_m;
      crack.closed = crack.normal_stress_Pa <= 0.0;
      crack.k = stressIntensity(params, crack.normal_stress_Pa, crack.shear_stress_Pa, half_length);
      crack.mts = maximumTangentialStress(crack.k);
      crack.state = classify(params, crack.mts.equivalent_Pa_sqrt_m);
      cracks.push_back(crack);
    }
  }
  return cracks;
}

CrackCut cutAlongCrack(World &world, int particle_id, int bond, double kink_angle_rad,
                       double local_fraction) {
  CrackCut cut;
  for (int id : world.aliveFragments()) {
    const Fragment &f = world.fragments()[id];
    if (f.particle == particle_id &&
        std::find(f.bonds.begin(), f.bonds.end(), bond) != f.bonds.end()) {
      cut.parent_fragment = id;
      break;
    }
  }
  if (cut.parent_fragment < 0) return cut; // already cut by an earlier failure
  Particle &particle = world.particle(particle_id);
  const Fragment fragment = world.fragments()[cut.parent_fragment];
  cut.parent_cells = int(fragment.cells.size());
  cut.parent_pose = world.fragmentPose(cut.parent_fragment);
  cut.split = splitAlongLine(particle.geometry, fragment.cells, fragment.bonds,
                             crackLine(particle.geometry.bonds[bond], kink_angle_rad));
  for (int b : cut.split.removed_bonds) particle.bond_intact[b] = 0;
  cut.new_fragments = world.splitFragment(cut.parent_fragment, cut.split.pieces);
  cut.pattern = classifyBreakage(cut.split, cut.parent_cells, local_fraction);
  cut.done = true;
  return cut;
}

int largestFragmentCells(const World &world, int particle) {
  int largest = 0;
  for (int id : world.aliveFragments())
    if (world.fragments()[id].particle == particle)
      largest = std::max(largest, int(world.fragments()[id].cells.size()));
  return largest;
}

} // namespace rc
