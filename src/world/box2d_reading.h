// Box2D's state read back in SI, shared by the worlds of src/world (World,
// WeldedCluster). Internal to src/world: the scale layer converts units.
#pragma once

#include "units/scale.h"
#include "world/world.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>

namespace rc::box2d_reading {

/// Gap between the true surfaces of a contact point, Box2D units: Box2D rounds
/// every polygon by a skin of b2_polygonRadius and reports separations between
/// the rounded shapes (a circle's radius is its true surface).
inline double trueSeparation(const b2Contact *contact, float separation) {
  auto skin = [](const b2Fixture *f) {
    return f->GetType() == b2Shape::e_polygon ? double(f->GetShape()->m_radius) : 0.0;
  };
  return double(separation) + skin(contact->GetFixtureA()) + skin(contact->GetFixtureB());
}

/// Manifold point i of a contact, with the impulses of a step of dt_box2d as forces.
inline ContactPoint contactPoint(const b2Contact *contact, const b2WorldManifold &manifold, int i,
                                 float normal_impulse, float tangent_impulse, const BodyRef &a,
                                 const BodyRef &b, const Scale &scale, double dt_box2d) {
  ContactPoint point;
  point.a = a;
  point.b = b;
  point.point_m = scale.toMetres(manifold.points[i]);
  point.normal = Vec2(manifold.normal.x, manifold.normal.y).normalized();
  point.normal_force_N = scale.toNewtons(normal_impulse / dt_box2d);
  point.tangent_force_N = scale.toNewtons(tangent_impulse / dt_box2d);
  point.friction = contact->GetFriction();
  point.separation_m = scale.toMetres(trueSeparation(contact, manifold.separations[i]));
  return point;
}

/// Largest displacement of a dynamic body in a step of dt_box2d over the given
/// length: translation plus the rotation felt one reference length from the centre.
inline double maxStepMotionRatio(const b2World &world, const Scale &scale, double dt_box2d,
                                 double reference_length_m) {
  double largest = 0.0;
  for (const b2Body *body = world.GetBodyList(); body; body = body->GetNext()) {
    if (body->GetType() != b2_dynamicBody) continue;
    const double motion =
        (double(body->GetLinearVelocity().Length()) +
         std::abs(double(body->GetAngularVelocity())) * scale.toBox2dLength(reference_length_m)) *
        dt_box2d;
    largest = std::max(largest, scale.toMetres(motion) / reference_length_m);
  }
  return largest;
}

} // namespace rc::box2d_reading
