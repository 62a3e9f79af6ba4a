#include "contact/world_contacts.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include <cmath>
#include <map>

namespace rc {

bool parseBondLoadModel(std::string_view text, BondLoadModel &out) {
  for (BondLoadModel model : {BondLoadModel::box2d, BondLoadModel::pair_split,
                              BondLoadModel::min_energy, BondLoadModel::soft})
    if (text == toString(model)) {
      out = model;
      return true;
    }
  return false;
}

const char *toString(BondLoadModel model) {
  switch (model) {
  case BondLoadModel::box2d:
    return "box2d";
  case BondLoadModel::pair_split:
    return "pair_split";
  case BondLoadModel::soft:
    return "soft";
  case BondLoadModel::min_energy:
    break;
  }
  return "min_energy";
}

std::vector<ContactPoint> minEnergyContactForces(const World &world,
                                                 const std::vector<ContactPoint> &contacts,
                                                 const ContactStiffness &stiffness,
                                                 BondLoadSolver *fragment_compliance,
                                                 MinEnergyResult *report, WorldImbalance *imbalance,
                                                 WorldDisplacement *displacement) {
  const Vec2 gravity = world.def().gravity_m_per_s2;
  EnergyProblem problem;
  std::vector<int> fragment_body(world.fragments().size(), -1);
  for (int id : world.aliveFragments()) {
    if (world.isHeld(id)) continue;
    fragment_body[id] = int(problem.bodies.size());
    EnergyBody body;
    body.centre_m = world.fragmentCentre_m(id);
    body.external_force_N = world.fragmentMass_kg(id) * gravity;
    problem.bodies.push_back(body);
  }
  std::vector<int> boundary_body(world.boundaryCount(), -1); // fixed ones are ground
  for (int b = 0; b < world.boundaryCount(); ++b) {
    if (!world.boundaryIsForceControlled(b) || world.boundaryIsHeld(b)) continue;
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
  // Index in the problem per contact point; -1 between two ground bodies.
  std::vector<int> problem_index(contacts.size(), -1);
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const ContactPoint &c = contacts[i];
    EnergyContact contact;
    contact.body_a = bodyOf(c.a);
    contact.body_b = bodyOf(c.b);
    if (contact.body_a < 0 && contact.body_b < 0) continue;
    problem_index[i] = int(problem.contacts.size());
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
      if (problem_index[i] < 0) continue;
      const Vec2 tangent(c.normal.y(), -c.normal.x());
      for (const auto &[ref, sign] : {std::pair{c.a, -1.0}, std::pair{c.b, 1.0}}) {
        if (ref.fragment < 0 || fragment_body[ref.fragment] < 0 ||
            world.fragments()[ref.fragment].bonds.empty())
          continue;
        const Pose pose = world.fragmentPose(ref.fragment);
        for (int component = 0; component < 2; ++component) {
          EnergyCompliance &block = by_fragment[ref.fragment];
          block.contact.push_back(problem_index[i]);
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
    if (problem_index[i] < 0) continue;
    out[i].normal_force_N = result.normal_force_N[problem_index[i]];
    out[i].tangent_force_N = result.tangent_force_N[problem_index[i]];
  }
  if (imbalance) {
    imbalance->fragment_N.assign(world.fragments().size(), 0.0);
    imbalance->boundary_N.assign(world.boundaryCount(), 0.0);
  }
  if (displacement) {
    displacement->fragment_m.assign(world.fragments().size(), Vec2::Zero());
    displacement->boundary_y_m.assign(world.boundaryCount(), 0.0);
  }
  for (std::size_t f = 0; f < fragment_body.size(); ++f) {
    if (fragment_body[f] < 0) continue;
    if (imbalance) imbalance->fragment_N[f] = result.body_residual_N[fragment_body[f]];
    if (displacement) displacement->fragment_m[f] = result.body_displacement_m[fragment_body[f]];
  }
  for (int b = 0; b < world.boundaryCount(); ++b) {
    if (boundary_body[b] < 0) continue;
    if (imbalance) imbalance->boundary_N[b] = result.body_residual_N[boundary_body[b]];
    if (displacement)
      displacement->boundary_y_m[b] = result.body_displacement_m[boundary_body[b]].y();
  }
  if (report) *report = result;
  return out;
}

namespace {

Vec2 tangentOf(const ContactPoint &c) {
  return {c.normal.y(), -c.normal.x()};
}
double cross2(const Vec2 &a, const Vec2 &b) {
  return a.x() * b.y() - a.y() * b.x();
}

// A body of the balance: fragment id, or -(boundary id + 2); -1 for none.
int bodyKey(const BodyRef &ref) {
  return ref.fragment >= 0 ? ref.fragment : -(ref.boundary + 2);
}

} // namespace

std::vector<ContactPoint> pairSplitContactForces(const std::vector<ContactPoint> &contacts) {
  std::map<std::pair<int, int>, std::vector<int>> pairs;
  for (int i = 0; i < int(contacts.size()); ++i)
    pairs[{bodyKey(contacts[i].a), bodyKey(contacts[i].b)}].push_back(i);
  std::vector<ContactPoint> out = contacts;
  for (const auto &[key, points] : pairs) {
    const int m = int(points.size());
    if (m < 2) continue; // one point: its force is what the pair needs
    Vec2 centre = Vec2::Zero();
    for (int i : points) centre += contacts[i].point_m;
    centre /= m;
    // Rows: F_x, F_y, M (about the points' centre, scaled by their spread) on side b.
    double spread = 0.0;
    for (int i : points) spread = std::max(spread, (contacts[i].point_m - centre).norm());
    if (spread == 0.0) spread = 1.0;
    Eigen::MatrixXd A(3, 2 * m);
    Eigen::VectorXd f(2 * m);
    for (int k = 0; k < m; ++k) {
      const ContactPoint &c = contacts[points[k]];
      const Vec2 arm = (c.point_m - centre) / spread;
      const Vec2 t = tangentOf(c);
      A.col(2 * k) << c.normal.x(), c.normal.y(), cross2(arm, c.normal);
      A.col(2 * k + 1) << t.x(), t.y(), cross2(arm, t);
      f[2 * k] = c.normal_force_N;
      f[2 * k + 1] = c.tangent_force_N;
    }
    const Eigen::VectorXd resultant = A * f;
    // Least norm: A^T (A A^T)^+ b, pseudo-inverse for collinear points.
    const Eigen::VectorXd least =
        A.transpose() * (A * A.transpose()).completeOrthogonalDecomposition().solve(resultant);
    for (int k = 0; k < m; ++k) {
      out[points[k]].normal_force_N = least[2 * k];
      out[points[k]].tangent_force_N = least[2 * k + 1];
    }
  }
  return out;
}

std::vector<ContactPoint> contactForces(BondLoadModel model, const World &world,
                                        const std::vector<ContactPoint> &contacts,
                                        const ContactStiffness &stiffness,
                                        BondLoadSolver *fragment_compliance,
                                        MinEnergyResult *report) {
  switch (model) {
  case BondLoadModel::box2d:
  case BondLoadModel::soft: // the world's contact forces as they are
    return contacts;
  case BondLoadModel::pair_split:
    return pairSplitContactForces(contacts);
  default:
    return minEnergyContactForces(world, contacts, stiffness, fragment_compliance, report);
  }
}

double selfEquilibratedShare(const World &world, const std::vector<ContactPoint> &contacts) {
  // Rows per body: F_x, F_y, M / L for fragments, F_y for force-controlled boundaries.
  std::map<int, int> first_row;
  int rows = 0;
  double length = 0.0;
  for (const ContactPoint &c : contacts)
    for (const BodyRef &ref : {c.a, c.b}) {
      const int key = bodyKey(ref);
      if (ref.fragment < 0 && !world.boundaryIsForceControlled(ref.boundary)) continue;
      if (first_row.emplace(key, rows).second) rows += ref.fragment >= 0 ? 3 : 1;
      if (ref.fragment >= 0) length += (c.point_m - world.fragmentCentre_m(ref.fragment)).norm();
    }
  if (contacts.empty() || rows == 0) return 0.0;
  length = std::max(length / double(contacts.size()), 1e-12);
  const int n = 2 * int(contacts.size());
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd f(n);
  for (int i = 0; i < int(contacts.size()); ++i) {
    const ContactPoint &c = contacts[i];
    const Vec2 directions[2] = {c.normal, tangentOf(c)};
    f[2 * i] = c.normal_force_N;
    f[2 * i + 1] = c.tangent_force_N;
    for (int k = 0; k < 2; ++k)
      for (const auto &[ref, sign] : {std::pair{c.a, -1.0}, std::pair{c.b, 1.0}}) {
        auto it = first_row.find(bodyKey(ref));
        if (it == first_row.end()) continue;
        const Vec2 d = sign * directions[k];
        if (ref.fragment >= 0) {
          entries.emplace_back(it->second, 2 * i + k, d.x());
          entries.emplace_back(it->second + 1, 2 * i + k, d.y());
          entries.emplace_back(it->second + 2, 2 * i + k,
                               cross2(c.point_m - world.fragmentCentre_m(ref.fragment), d) /
                                   length);
        } else {
          entries.emplace_back(it->second, 2 * i + k, d.y());
        }
      }
  }
  Eigen::SparseMatrix<double> A(rows, n);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseMatrix<double> normal = A * A.transpose();
  // A body's rows can be dependent (e.g. one contact point): a tiny ridge keeps
  // the factorization defined without changing the projection measurably.
  Eigen::SparseMatrix<double> ridge(rows, rows);
  ridge.setIdentity();
  normal += 1e-12 * ridge;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  const Eigen::VectorXd needed = A.transpose() * solver.solve(A * f);
  double self = 0.0, total = 0.0;
  for (int i = 0; i < int(contacts.size()); ++i) {
    self += std::hypot(f[2 * i] - needed[2 * i], f[2 * i + 1] - needed[2 * i + 1]);
    total += std::hypot(f[2 * i], f[2 * i + 1]);
  }
  return total > 0.0 ? self / total : 0.0;
}

} // namespace rc
