#include "bonds/bond_loads.h"

namespace rc {

const BondNetwork &BondLoadSolver::network(const World &world, int fragment_id) {
  auto &network = networks_[fragment_id];
  if (!network) {
    const Fragment &fragment = world.fragments()[fragment_id];
    network = std::make_unique<BondNetwork>(world.particle(fragment.particle).geometry,
                                            fragment.cells, fragment.bonds, stiffness_);
    factorizations_ += network->factorizationCount();
  }
  return *network;
}

std::vector<FragmentBondForces> BondLoadSolver::solve(const World &world,
                                                      const std::vector<ContactPoint> &contacts,
                                                      double force_factor, double gravity_factor) {
  const std::vector<int> alive = world.aliveFragments();
  // Drop networks of fragments that were split.
  for (auto it = networks_.begin(); it != networks_.end();)
    it = world.fragments()[it->first].alive ? std::next(it) : networks_.erase(it);

  std::map<int, std::vector<CellLoad>> loads;
  auto addLoad = [&](const BodyRef &side, const Vec2 &force_world, const Vec2 &point_world) {
    if (side.fragment < 0) return;
    const Pose pose = world.fragmentPose(side.fragment);
    loads[side.fragment].push_back({side.cell, pose.rotateToParticle(force_world),
                                    pose.rotateToParticle(point_world - pose.position_m)});
  };
  for (const ContactPoint &contact : contacts) {
    const Vec2 tangent(contact.normal.y(), -contact.normal.x());
    const Vec2 on_b = force_factor *
                      (contact.normal_force_N * contact.normal + contact.tangent_force_N * tangent);
    addLoad(contact.b, on_b, contact.point_m);
    addLoad(contact.a, -on_b, contact.point_m);
  }

  std::vector<FragmentBondForces> result;
  for (int id : alive) {
    const Fragment &fragment = world.fragments()[id];
    if (fragment.bonds.empty()) continue;
    const Particle &particle = world.particle(fragment.particle);
    const BondNetwork &fragment_network = network(world, id);
    std::vector<CellLoad> cell_loads = loads[id];
    const Vec2 gravity = world.def().gravity_m_per_s2;
    if (gravity_factor != 0.0 && gravity.squaredNorm() > 0.0) {
      const Pose pose = world.fragmentPose(id);
      const double cell_mass = world.def().density_kg_per_m3 * particle.geometry.cellArea_m2();
      const Vec2 weight = pose.rotateToParticle(gravity_factor * cell_mass * gravity);
      for (int cell : fragment.cells)
        cell_loads.push_back({cell, weight, particle.geometry.cell_centres_m[cell]});
    }
    FragmentBondForces entry;
    entry.fragment = id;
    entry.bonds = fragment_network.bonds();
    entry.forces = fragment_network.solve(cell_loads);
    entry.energy_J = fragment_network.energy_J(entry.forces);
    result.push_back(std::move(entry));
  }
  return result;
}

} // namespace rc
