#include "relax/newton_static.h"

#include "relax/soft_balance.h"
#include "units/stop_request.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>

namespace rc {

namespace {

// Levenberg-Marquardt shift, a share of each diagonal entry: divided after an
// iteration that lowered the residual, multiplied after one that raised it.
constexpr double kShiftStart = 1e-3;
constexpr double kShiftMin = 1e-6;
constexpr double kShiftMax = 1e3;
constexpr double kShiftDown = 3.0;
constexpr double kShiftUp = 4.0;
// Diagonal floor, a share of kn (per m, or per m of arc for a rotation), that
// keeps a body without contacts from making the matrix singular; its step
// is then the per-body cap.
constexpr double kFloorShare = 1e-9;
// A point sticks while its tangential force is below this share of its cap.
constexpr double kSlideShare = 1.0 - 1e-9;

} // namespace

QuasiStaticReport relaxNewton(World &world, const QuasiStaticDef &def,
                              const QuasiStaticPlaten &platen) {
  QuasiStaticReport report;
  detail::SoftBodies bodies(world, def, platen);
  const std::vector<int> &alive = bodies.alive;
  const bool servo = bodies.servo;
  std::vector<Vec2> &centre = bodies.centre;
  std::vector<double> &angle = bodies.angle;
  const std::vector<double> &radius = bodies.radius;
  BodyIncrements &moved = bodies.moved;
  const BodyLoads &loads = bodies.loads;

  // Unknowns: x, y and radius x angle of every alive fragment (all in m), then the platen's y.
  std::vector<int> dof(bodies.fragment_count, -1);
  for (std::size_t k = 0; k < alive.size(); ++k) dof[alive[k]] = int(3 * k);
  const int platen_dof = servo ? int(3 * alive.size()) : -1;
  const int dof_count = int(3 * alive.size()) + (servo ? 1 : 0);

  const double kn = def.law.normal_N_per_m, ks = def.law.shear_N_per_m;
  const double floor = kFloorShare * kn;
  double shift = kShiftStart;
  double trust_m = def.max_step_m; // trust radius of the next step
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::SparseMatrix<double> stiffness(dof_count, dof_count);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  Eigen::VectorXd rhs(dof_count), step(dof_count), last_rhs(dof_count);

  // Columns and the 2 x 3 Jacobian of a contact point's displacement on one side.
  struct Side {
    int column[3] = {-1, -1, -1};
    double jacobian[2][3] = {{0, 0, 0}, {0, 0, 0}};
    int count = 0;
  };
  auto sideOf = [&](const BodyRef &ref, const Vec2 &point) {
    Side side;
    if (ref.fragment >= 0) {
      const int base = dof[ref.fragment];
      const Vec2 arm = point - centre[ref.fragment];
      const double r = radius[ref.fragment];
      side.count = 3;
      for (int c = 0; c < 3; ++c) side.column[c] = base + c;
      side.jacobian[0][0] = side.jacobian[1][1] = 1.0;
      side.jacobian[0][2] = -arm.y() / r; // the rotation unknown is r x angle
      side.jacobian[1][2] = arm.x() / r;
    } else if (ref.boundary == platen.boundary && servo) {
      side.count = 1;
      side.column[0] = platen_dof;
      side.jacobian[1][0] = 1.0;
    }
    return side;
  };

  for (;;) {
    checkStopNow();
    const double worst = bodies.worstResidual();
    report.worst_residual = worst;
    if (worst <= 1.0) {
      report.converged = true;
      break;
    }
    if (report.iterations >= def.max_iterations) break;
    for (int id : alive) {
      const Vec2 f = bodies.force(id);
      rhs(dof[id]) = f.x();
      rhs(dof[id] + 1) = f.y();
      rhs(dof[id] + 2) = loads.fragment_Nm[id] / radius[id];
    }
    if (servo) rhs(platen_dof) = bodies.platenForce();
    if (report.iterations > 0) {
      // The last step lowered the energy if the work of the mean force over it
      // (trapezoid rule) is positive: a merit that needs no energy function,
      // so it holds with friction's history too.
      const bool better = (last_rhs + rhs).dot(step) > 0.0;
      shift =
          better ? std::max(shift / kShiftDown, kShiftMin) : std::min(shift * kShiftUp, kShiftMax);
      trust_m = better ? std::min(2.0 * trust_m, def.max_step_m) : std::max(0.25 * trust_m, 1e-9);
    }

    // Tangent stiffness: kn n n^T on every touching point, ks t t^T on those that stick.
    triplets.clear();
    for (int i = 0; i < dof_count; ++i) triplets.emplace_back(i, i, floor);
    for (const ContactPoint &c : world.contacts()) {
      if (c.normal_force_N <= 0.0) continue;
      const Vec2 n = c.normal, t(n.y(), -n.x());
      const bool sticks = std::abs(c.tangent_force_N) < kSlideShare * c.friction * c.normal_force_N;
      Eigen::Matrix2d k = kn * n * n.transpose();
      if (sticks) k += ks * t * t.transpose();
      const Side sides[2] = {sideOf(c.a, c.point_m), sideOf(c.b, c.point_m)};
      const double sign[2] = {-1.0, 1.0}; // the displacement is b's less a's
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          for (int p = 0; p < sides[i].count; ++p) {
            const Eigen::Vector2d jp(sides[i].jacobian[0][p], sides[i].jacobian[1][p]);
            const Eigen::Vector2d kj = k * jp;
            for (int q = 0; q < sides[j].count; ++q) {
              if (sides[j].column[q] > sides[i].column[p]) continue; // lower triangle
              const Eigen::Vector2d jq(sides[j].jacobian[0][q], sides[j].jacobian[1][q]);
              triplets.emplace_back(sides[i].column[p], sides[j].column[q],
                                    sign[i] * sign[j] * kj.dot(jq));
            }
          }
    }
    stiffness.setFromTriplets(triplets.begin(), triplets.end());
    for (int i = 0; i < dof_count; ++i) {
      double &d = stiffness.coeffRef(i, i);
      d += shift * d;
    }
    solver.compute(stiffness);
    step = solver.solve(rhs);

    // The step scaled as a whole to the trust radius over the load-bearing
    // bodies and the platen; a rattler's own step is cut to it alone.
    auto lengthOf = [&](int id) {
      return std::hypot(step(dof[id]), step(dof[id] + 1)) + std::abs(step(dof[id] + 2));
    };
    double largest_m = servo ? std::abs(step(platen_dof)) : 0.0;
    for (int id : alive)
      if (!bodies.rattles(id)) largest_m = std::max(largest_m, lengthOf(id));
    if (!std::isfinite(largest_m)) break;
    if (largest_m > trust_m) step *= trust_m / largest_m;
    for (int id : alive) {
      Vec2 move(step(dof[id]), step(dof[id] + 1));
      double arc = step(dof[id] + 2);
      const double length = lengthOf(id);
      if (length == 0.0) continue;
      if (length > trust_m) {
        move *= trust_m / length;
        arc *= trust_m / length;
        step.segment<2>(dof[id]) = Eigen::Vector2d(move.x(), move.y());
        step(dof[id] + 2) = arc;
      }
      moved.fragment_m[id] = move;
      moved.fragment_rad[id] = arc / radius[id];
      detail::moveFragment(world, id, moved, radius[id], centre[id], angle[id]);
      bodies.ever_moved[id] = 1;
    }
    if (servo) {
      const double dy = step(platen_dof);
      moved.boundary_y_m[platen.boundary] = dy;
      bodies.platen_y += dy;
      world.placeBoundary(platen.boundary, bodies.platen_y);
    }
    last_rhs = rhs;
    world.softContactLoads(def.law, &moved, bodies.loads);
    for (int id : alive) {
      moved.fragment_m[id] = Vec2::Zero();
      moved.fragment_rad[id] = 0.0;
    }
    if (servo) moved.boundary_y_m[platen.boundary] = 0.0;
    ++report.iterations;
  }
  world.finishPlacing();
  report.moved_fragments = bodies.movedCount();
  report.region_fragments = int(alive.size());
  return report;
}

} // namespace rc
