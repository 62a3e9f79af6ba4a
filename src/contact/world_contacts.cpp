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
