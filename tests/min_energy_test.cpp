#include "contact/min_energy.h"
#include "contact/world_contacts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <gsl/gsl_rng.h>

using namespace rc;
using Eigen::Vector2d;

namespace {

// The closed forms are checked with stiff equilibrium rows (softness 1e-9,
// feasible statics): statics holds to about 1e-9 of the load, and the 1/eps
// conditioning of the solve leaves about 1e-7 of rounding; hence 1e-6. The
// default softness (1e-7) is exercised on specimens.
constexpr double kRelTol = 1e-6;
MinEnergySettings exact() {
  MinEnergySettings settings;
  settings.equilibrium_softness = 1e-9;
  return settings;
}

EnergyContact contact(int a, int b, Vector2d point, Vector2d normal, double mu = 0.0,
                      double compliance = 1.0 / 1.5e8) {
  EnergyContact c;
  c.body_a = a;
  c.body_b = b;
  c.point_m = point;
  c.normal = normal.normalized();
  c.friction = mu;
  c.normal_compliance_m_per_N = c.tangent_compliance_m_per_N = compliance;
  return c;
}

EnergyBody body(Vector2d centre, Vector2d force = Vector2d::Zero()) {
  EnergyBody b;
  b.centre_m = centre;
  b.external_force_N = force;
  return b;
}

EnergyBody platen(Vector2d centre, double load_N) {
  EnergyBody b = body(centre, Vector2d(0.0, -load_N));
  b.balance_x = false; // guided
  b.balance_moment = false;
  return b;
}

} // namespace

TEST(MinEnergy, ColumnUnderAPlatenCarriesExactlyThePlatenLoad) {
  // Ground, three stacked bodies (two contacts per interface at x = +-2 mm),
  // platen load P on top: every contact carries P/2 by symmetry.
  const double P = 1e5, a = 2e-3, h = 0.01;
  EnergyProblem problem;
  for (int k = 0; k < 3; ++k) problem.bodies.push_back(body({0.0, (k + 0.5) * h}));
  problem.bodies.push_back(platen({0.0, 3.5 * h}, P));
  for (int k = 0; k < 4; ++k)
    for (double x : {-a, a}) problem.contacts.push_back(contact(k - 1, k, {x, k * h}, {0, 1}, 0.7));
  const MinEnergyResult r = solveMinEnergy(problem, exact());
  ASSERT_TRUE(r.converged);
  for (std::size_t i = 0; i < problem.contacts.size(); ++i) {
    EXPECT_NEAR(r.normal_force_N[i], P / 2, kRelTol * P) << i;
    EXPECT_NEAR(r.tangent_force_N[i], 0.0, kRelTol * P) << i;
  }
  EXPECT_LT(r.equilibrium_residual, 1e-7);
}

TEST(MinEnergy, WedgedBodyLosesItsLockedInSqueeze) {
  // The middle body of a column is also held between two walls; Box2D-like
  // start forces squeeze it with 4 P sideways. Nothing needs that squeeze, so
  // the minimum-energy forces drop it to zero while the column carries P.
  const double P = 1e5, h = 0.01;
  EnergyProblem problem;
  problem.bodies = {body({0, 0.5 * h}), platen({0, 1.5 * h}, P)};
  problem.contacts = {contact(-1, 0, {0, 0}, {0, 1}), contact(0, 1, {0, h}, {0, 1}),
                      contact(-1, 0, {-0.005, 0.5 * h}, {1, 0}),
                      contact(-1, 0, {0.005, 0.5 * h}, {-1, 0})};
  const std::vector<double> start_n = {P, P, 4 * P, 4 * P}, start_t = {0, 0, 0, 0};
  const MinEnergyResult r = solveMinEnergy(problem, exact(), start_n, start_t);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.normal_force_N[0], P, kRelTol * P);
  EXPECT_NEAR(r.normal_force_N[1], P, kRelTol * P);
  EXPECT_NEAR(r.normal_force_N[2], 0.0, kRelTol * P);
  EXPECT_NEAR(r.normal_force_N[3], 0.0, kRelTol * P);
}

TEST(MinEnergy, ThreeSpringsShareTheLoadAsCompatibilityRequires) {
  // A rigid body on three contact springs of different stiffness under an
  // eccentric load: the answer is the compatible one, f_i = k_i (d + t x_i),
  // with sum f_i = P and sum f_i x_i = P x0.
  const double P = 2e4, x0 = 0.7e-3;
  const double xs[3] = {-2e-3, 0.5e-3, 3e-3}, ks[3] = {1e8, 3e8, 2e8};
  EnergyProblem problem;
  problem.bodies = {body({0, 0.005}, {0, -P})};
  problem.bodies[0].external_moment_N_m = x0 * -P; // load applied at (x0, y_c)
  for (int i = 0; i < 3; ++i)
    problem.contacts.push_back(contact(-1, 0, {xs[i], 0}, {0, 1}, 0.5, 1.0 / ks[i]));
  const MinEnergyResult r = solveMinEnergy(problem, exact());
  ASSERT_TRUE(r.converged);
  double s0 = 0, s1 = 0, s2 = 0;
  for (int i = 0; i < 3; ++i) {
    s0 += ks[i];
    s1 += ks[i] * xs[i];
    s2 += ks[i] * xs[i] * xs[i];
  }
  // [s0 s1; s1 s2] [d; t] = [P; P x0]
  const double det = s0 * s2 - s1 * s1;
  const double d = (P * s2 - s1 * P * x0) / det, t = (s0 * P * x0 - s1 * P) / det;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.normal_force_N[i], ks[i] * (d + t * xs[i]), kRelTol * P) << i;
    EXPECT_NEAR(r.tangent_force_N[i], 0.0, kRelTol * P);
  }
}

TEST(MinEnergy, BlockOnAnInclineHoldsUpToTheFrictionLimit) {
  const double W = 1e3, mu = 0.5;
  for (double ratio : {0.6, 1.0}) { // tan(phi) / mu
    const double phi = std::atan(ratio * mu);
    const Vector2d n(-std::sin(phi), std::cos(phi));
    EnergyProblem problem;
    problem.bodies = {body({0, 0}, {0, -W})};
    problem.bodies[0].balance_moment = false;
    problem.contacts = {contact(-1, 0, {0, 0}, n, mu)};
    const MinEnergyResult r = solveMinEnergy(problem, exact());
    ASSERT_TRUE(r.converged);
    EXPECT_NEAR(r.normal_force_N[0], W * std::cos(phi), kRelTol * W);
    // t = (n_y, -n_x) points up the slope; friction holds the block there.
    EXPECT_NEAR(r.tangent_force_N[0], W * std::sin(phi), kRelTol * W);
    EXPECT_LE(std::abs(r.tangent_force_N[0]), mu * r.normal_force_N[0] * (1 + 1e-9));
    EXPECT_LT(r.equilibrium_residual, 1e-7);
  }
  // Beyond the limit no contact force can hold it: the residual says so and
  // the contact sits on the cone.
  const double phi = std::atan(1.5 * mu);
  EnergyProblem problem;
  problem.bodies = {body({0, 0}, {0, -W})};
  problem.bodies[0].balance_moment = false;
  problem.contacts = {contact(-1, 0, {0, 0}, {-std::sin(phi), std::cos(phi)}, mu)};
  const MinEnergyResult r = solveMinEnergy(problem, exact());
  EXPECT_GT(r.equilibrium_residual, 1e-3);
  EXPECT_NEAR(std::abs(r.tangent_force_N[0]), mu * r.normal_force_N[0], 1e-9 * W);
}

TEST(MinEnergy, NoTensionOpensAContact) {
  // Load far outside the two supports of a body: the far contact would need
  // tension; it opens instead, and the body can only be balanced with a residual.
  const double P = 1e3;
  EnergyProblem problem;
  problem.bodies = {body({0, 0.005}, {0, -P})};
  problem.bodies[0].external_moment_N_m = 1e-3 * -P; // load at x = 1 mm, inside
  problem.contacts = {contact(-1, 0, {-2e-3, 0}, {0, 1}), contact(-1, 0, {2e-3, 0}, {0, 1})};
  MinEnergyResult r = solveMinEnergy(problem, exact());
  EXPECT_NEAR(r.normal_force_N[0], 0.25 * P, kRelTol * P); // lever rule
  EXPECT_NEAR(r.normal_force_N[1], 0.75 * P, kRelTol * P);
  problem.bodies[0].external_moment_N_m = 3e-3 * -P; // load at x = 3 mm, outside
  r = solveMinEnergy(problem, exact());
  EXPECT_GE(r.normal_force_N[0], 0.0);
  EXPECT_EQ(r.contacts_open, 1);
  EXPECT_GT(r.equilibrium_residual, 1e-3);
}

TEST(MinEnergy, AnswerDoesNotDependOnTheStart) {
  // A small frictional packing-like problem, solved from different start forces.
  const double P = 5e4;
  EnergyProblem problem;
  problem.bodies = {body({-0.004, 0.004}), body({0.004, 0.004}), body({0.0, 0.011}),
                    platen({0, 0.02}, P)};
  problem.contacts = {
      contact(-1, 0, {-0.006, 0}, {0, 1}, 0.7),
      contact(-1, 0, {-0.002, 0}, {0, 1}, 0.7),
      contact(-1, 1, {0.002, 0}, {0, 1}, 0.7),
      contact(-1, 1, {0.006, 0}, {0, 1}, 0.7),
      contact(0, 1, {0, 0.004}, {1, 0}, 0.7),
      contact(0, 2, {-0.002, 0.008}, {0.5, 0.8}, 0.7),
      contact(1, 2, {0.002, 0.008}, {-0.5, 0.8}, 0.7),
      contact(2, 3, {-0.001, 0.015}, {0, 1}, 0.0),
      contact(2, 3, {0.001, 0.015}, {0, 1}, 0.0),
  };
  const MinEnergyResult cold = solveMinEnergy(problem, exact());
  ASSERT_TRUE(cold.converged);
  for (int seed = 1; seed < 6; ++seed) {
    std::vector<double> n, t;
    for (std::size_t i = 0; i < problem.contacts.size(); ++i) {
      n.push_back(P * std::fmod(0.37 * seed * (i + 1), 3.0));
      t.push_back(P * (std::fmod(0.11 * seed * (i + 2), 1.0) - 0.5));
    }
    const MinEnergyResult warm = solveMinEnergy(problem, exact(), n, t);
    ASSERT_TRUE(warm.converged);
    for (std::size_t i = 0; i < problem.contacts.size(); ++i) {
      EXPECT_NEAR(warm.normal_force_N[i], cold.normal_force_N[i], 1e-8 * P);
      EXPECT_NEAR(warm.tangent_force_N[i], cold.tangent_force_N[i], 1e-8 * P);
    }
  }
}

TEST(BondLoadModelNames, RoundTrip) {
  for (BondLoadModel model :
       {BondLoadModel::box2d, BondLoadModel::pair_split, BondLoadModel::min_energy}) {
    BondLoadModel parsed = BondLoadModel::box2d;
    ASSERT_TRUE(parseBondLoadModel(toString(model), parsed)) << toString(model);
    EXPECT_EQ(parsed, model);
  }
  BondLoadModel unused;
  EXPECT_FALSE(parseBondLoadModel("rigid", unused));
}

namespace {

// Independent reference for tiny problems: enumerate which force components
// vanish, solve each equality-constrained problem densely, keep the feasible
// one of least objective. Variables per contact: f_n and f_t; the cone
// |f_t| <= mu f_n becomes, for each sign of sliding, f_t = +-mu f_n.
struct Reference {
  std::vector<double> fn, ft;
};

Reference bruteForce(const EnergyProblem &p, double softness_weight) {
  const int m = int(p.contacts.size());
  // Rows: F_x, F_y, M per body (all bodies balanced in these tests).
  const int rows = 3 * int(p.bodies.size());
  double best = std::numeric_limits<double>::infinity();
  Reference out{std::vector<double>(m, 0.0), std::vector<double>(m, 0.0)};
  // Each contact: 0 open, 1 stick (fn, ft free), 2 slide + (ft = mu fn), 3 slide -.
  std::vector<int> state(m, 0);
  const int combos = int(std::pow(4, m));
  for (int code = 0; code < combos; ++code) {
    int c = code;
    for (int i = 0; i < m; ++i, c /= 4) state[i] = c % 4;
    // Unknowns: per stick contact 2, per sliding contact 1.
    std::vector<std::pair<int, int>> unknowns; // (contact, kind: 0 fn, 1 ft, 2 slide+, 3 slide-)
    for (int i = 0; i < m; ++i) {
      if (state[i] == 1) {
        unknowns.push_back({i, 0});
        unknowns.push_back({i, 1});
      } else if (state[i] >= 2) {
        if (p.contacts[i].friction == 0.0) goto next;
        unknowns.push_back({i, state[i]});
      }
    }
    {
      const int n = int(unknowns.size());
      Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, n), C = Eigen::MatrixXd::Zero(n, n);
      Eigen::VectorXd b(rows);
      for (std::size_t k = 0; k < p.bodies.size(); ++k) {
        b[3 * k] = -p.bodies[k].external_force_N.x();
        b[3 * k + 1] = -p.bodies[k].external_force_N.y();
        b[3 * k + 2] = -p.bodies[k].external_moment_N_m;
      }
      auto forceOf = [&](int u, double &dfn, double &dft) {
        const auto [i, kind] = unknowns[u];
        const double mu = p.contacts[i].friction;
        dfn = kind == 1 ? 0.0 : 1.0;
        dft = kind == 0 ? 0.0 : kind == 1 ? 1.0 : kind == 2 ? mu : -mu;
      };
      for (int u = 0; u < n; ++u) {
        const EnergyContact &ct = p.contacts[unknowns[u].first];
        double dfn, dft;
        forceOf(u, dfn, dft);
        const Eigen::Vector2d t(ct.normal.y(), -ct.normal.x());
        const Eigen::Vector2d f = dfn * ct.normal + dft * t;
        for (int side = 0; side < 2; ++side) {
          const int body = side ? ct.body_b : ct.body_a;
          if (body < 0) continue;
          const double s = side ? 1.0 : -1.0;
          const Eigen::Vector2d arm = ct.point_m - p.bodies[body].centre_m;
          A(3 * body, u) += s * f.x();
          A(3 * body + 1, u) += s * f.y();
          A(3 * body + 2, u) += s * (arm.x() * f.y() - arm.y() * f.x());
        }
        for (int v = 0; v < n; ++v) {
          if (unknowns[v].first != unknowns[u].first) continue;
          double gfn, gft;
          forceOf(v, gfn, gft);
          C(u, v) +=
              dfn * gfn * ct.normal_compliance_m_per_N + dft * gft * ct.tangent_compliance_m_per_N;
        }
      }
      // Stiff least squares on the equilibrium plus the energy.
      const Eigen::MatrixXd H = C + softness_weight * A.transpose() * A;
      const Eigen::VectorXd x = H.ldlt().solve(softness_weight * A.transpose() * b);
      bool feasible = true;
      std::vector<double> fn(m, 0.0), ft(m, 0.0);
      for (int u = 0; u < n; ++u) {
        double dfn, dft;
        forceOf(u, dfn, dft);
        fn[unknowns[u].first] += dfn * x[u];
        ft[unknowns[u].first] += dft * x[u];
      }
      for (int i = 0; i < m; ++i)
        feasible = feasible && fn[i] >= -1e-9 &&
                   std::abs(ft[i]) <= p.contacts[i].friction * fn[i] + 1e-9 * (1 + fn[i]);
      const double objective =
          0.5 * x.dot(C * x) + 0.5 * softness_weight * (A * x - b).squaredNorm();
      if (feasible && objective < best) {
        best = objective;
        out = {fn, ft};
      }
    }
  next:;
  }
  return out;
}

} // namespace

TEST(MinEnergy, AgreesWithBruteForceOnRandomSmallProblems) {
  // Two bodies on the ground and against each other, random contact geometry
  // and loads: the interior-point answer must match the enumerated optimum
  // (relative 1e-5: both solve the same stiff penalty to about that).
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 17);
  for (int trial = 0; trial < 20; ++trial) {
    EnergyProblem problem;
    const double P = 1e4;
    problem.bodies = {body({-0.01, 0.01}, {0.2 * P * (gsl_rng_uniform(rng) - 0.5), -P}),
                      body({0.01, 0.01}, {0.2 * P * (gsl_rng_uniform(rng) - 0.5), -P})};
    problem.bodies[0].external_moment_N_m = 0.002 * P * (gsl_rng_uniform(rng) - 0.5);
    for (int k = 0; k < 2; ++k)
      for (double dx : {-0.006, 0.006})
        problem.contacts.push_back(contact(-1, k, {problem.bodies[k].centre_m.x() + dx, 0.0},
                                           {0.3 * (gsl_rng_uniform(rng) - 0.5), 1.0}, 0.5));
    problem.contacts.push_back(
        contact(0, 1, {0.0, 0.012}, {1.0, 0.2 * (gsl_rng_uniform(rng) - 0.5)}, 0.5));
    const MinEnergyResult r = solveMinEnergy(problem, exact());
    // The loads are within what the supports and friction can carry, so both
    // answers are the exact statics; the reference's rows weigh 1e10 times the
    // compliance (stiff, yet well inside double precision).
    const Reference ref = bruteForce(problem, 1e10 / 1.5e8); // 1e10 times the compliance
    for (std::size_t i = 0; i < problem.contacts.size(); ++i) {
      EXPECT_NEAR(r.normal_force_N[i], ref.fn[i], 1e-5 * P) << trial << " " << i;
      EXPECT_NEAR(r.tangent_force_N[i], ref.ft[i], 1e-5 * P) << trial << " " << i;
    }
  }
  gsl_rng_free(rng);
}
