#include "contact/world_contacts.h"

namespace rc {

bool parseBondLoadModel(std::string_view text, BondLoadModel &out) {
  if (text == "box2d")
    out = BondLoadModel::box2d;
  else if (text == "min_energy")
    out = BondLoadModel::min_energy;
  else
    return false;
  return true;
}

const char *toString(BondLoadModel model) {
  return model == BondLoadModel::box2d ? "box2d" : "min_energy";
}

std::vector<ContactPoint> minEnergyContactForces(const World &world,
                                                 const std::vector<ContactPoint> &contacts,
                                                 const ContactStiffness &stiffness,
                                                 BondLoadSolver *fragment_compliance,
                                                 MinEnergyResult *report) {
  const Vec2 gravity = world.def().gravity_m_per_s2;
  EnergyProblem problem;
  std::vector<int> fragment_body(world.fragments().size(), -1);
  for (int id : world.aliveFragments()) {
    fragment_body[id] = int(problem.bodies.size());
    EnergyBody body;
    body.centre_m = world.fragmentCentre_m(id);
    body.external_force_N = world.fragmentMass_kg(id) * gravity;
    problem.bodies.push_back(body);
  }
  std::vector<int> boundary_body(world.boundaryCount(), -1); // fixed ones are ground
  for (int b = 0; b < world.boundaryCount(); ++b) {
    if (!world.boundaryIsForceControlled(b)) continue;
    boundary_body[b] = int(problem.bodies.size());
    EnergyBody body;
    body.centre_m = world.boundaryPosition_m(b);
    body.external_force_N =
        world.boundaryMass_kg(b) * gravity + Vec2(0.0, world.boundaryForceY_N(b));
    body.balance_x = false;
    body.balance_moment = false;
    problem.bodies.push_back(body);
  }
  auto bodyOf = [&](const BodyRef &ref) {
    return ref.fragment >= 0 ? fragment_body[ref.fragment] : boundary_body[ref.boundary];
  };
  std::vector<double> start_normal, start_tangent;
  for (const ContactPoint &c : contacts) {
    EnergyContact contact;
    contact.body_a = bodyOf(c.a);
    contact.body_b = bodyOf(c.b);
    contact.point_m = c.point_m;
    contact.normal = c.normal;
    contact.friction = c.friction;
    contact.normal_compliance_m_per_N = 1.0 / stiffness.normal_N_per_m;
    contact.tangent_compliance_m_per_N = 1.0 / stiffness.shear_N_per_m;
    problem.contacts.push_back(contact);
    start_normal.push_back(c.normal_force_N);
    start_tangent.push_back(c.tangent_force_N);
  }
  if (fragment_compliance) {
    // Per fragment: unit loads along n and t at each of its contact points.
    std::vector<EnergyCompliance> by_fragment(world.fragments().size());
    std::vector<std::vector<CellLoad>> unit_loads(world.fragments().size());
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const ContactPoint &c = contacts[i];
      const Vec2 tangent(c.normal.y(), -c.normal.x());
      for (const auto &[ref, sign] : {std::pair{c.a, -1.0}, std::pair{c.b, 1.0}}) {
        if (ref.fragment < 0 || world.fragments()[ref.fragment].bonds.empty()) continue;
        const Pose pose = world.fragmentPose(ref.fragment);
        for (int component = 0; component < 2; ++component) {
          EnergyCompliance &block = by_fragment[ref.fragment];
          block.contact.push_back(int(i));
          block.component.push_back(component);
          block.sign.push_back(sign);
          const Vec2 direction = component == 0 ? c.normal : tangent;
          unit_loads[ref.fragment].push_back({ref.cell, pose.rotateToParticle(direction),
                                              pose.rotateToParticle(c.point_m - pose.position_m)});
        }
      }
    }
    for (std::size_t f = 0; f < by_fragment.size(); ++f) {
      if (by_fragment[f].contact.empty()) continue;
      by_fragment[f].compliance_m_per_N =
          fragment_compliance->network(world, int(f)).compliance(unit_loads[f]);
      problem.couplings.push_back(std::move(by_fragment[f]));
    }
  }
  const MinEnergyResult result = solveMinEnergy(problem, {}, start_normal, start_tangent);
  std::vector<ContactPoint> out = contacts;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].normal_force_N = result.normal_force_N[i];
    out[i].tangent_force_N = result.tangent_force_N[i];
  }
  if (report) *report = result;
  return out;
}

} // namespace rc
