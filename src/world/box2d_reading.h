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

/// A body's transform in double precision, Box2D units.
struct PreciseTransform {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double cos = 1.0, sin = 0.0;
  Eigen::Vector2d rotate(const b2Vec2 &v) const {
    return {cos * v.x - sin * v.y, sin * v.x + cos * v.y};
  }
  Eigen::Vector2d apply(const b2Vec2 &v) const { return rotate(v) + position; }
  Eigen::Vector2d apply(const Eigen::Vector2d &v) const {
    return Eigen::Vector2d(cos * v.x() - sin * v.y(), sin * v.x() + cos * v.y()) + position;
  }
};

/// What b2WorldManifold::Initialize gives (normal from A to B, points midway
/// between the rounded surfaces, separations between them), in double from
/// double transforms. Box2D computes a face manifold's clip points in float
/// world coordinates: 15 nm off the incident edge at 200 mm in mm units,
/// which is 1e-3 of a contact's force in the overlap. They are put back on
/// the incident polygon's edge, whose vertices are exact in its frame, so
/// the separations are exact to about 1e-7 of a cell.
struct PreciseManifold {
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();
  Eigen::Vector2d points[b2_maxManifoldPoints];
  double separations[b2_maxManifoldPoints] = {};
};
/// The incident polygon's edge that faces the reference normal (incident
/// frame), as b2CollidePolygons chose it: the edge its clip points lie on.
struct IncidentEdge {
  bool polygon = false; ///< false: a circle, whose manifold point is its exact centre
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d::Zero();
};
inline IncidentEdge incidentEdge(const b2Shape &incident, const Eigen::Vector2d &normal) {
  IncidentEdge edge;
  if (incident.GetType() != b2Shape::e_polygon) return edge;
  const auto &polygon = static_cast<const b2PolygonShape &>(incident);
  int index = 0;
  double most_opposed = 1e300;
  for (int i = 0; i < polygon.m_count; ++i) {
    const double d = normal.x() * polygon.m_normals[i].x + normal.y() * polygon.m_normals[i].y;
    if (d < most_opposed) {
      most_opposed = d;
      index = i;
    }
  }
  const b2Vec2 &v1 = polygon.m_vertices[index],
               &v2 = polygon.m_vertices[index + 1 < polygon.m_count ? index + 1 : 0];
  edge.polygon = true;
  edge.from = Eigen::Vector2d(v1.x, v1.y);
  edge.to = Eigen::Vector2d(v2.x, v2.y);
  return edge;
}
/// A clip point (incident frame) moved onto its incident edge.
inline Eigen::Vector2d onIncidentEdge(const IncidentEdge &edge, const b2Vec2 &point) {
  const Eigen::Vector2d p(point.x, point.y);
  if (!edge.polygon) return p;
  const double ex = edge.to.x() - edge.from.x(), ey = edge.to.y() - edge.from.y();
  const double t =
      ((p.x() - edge.from.x()) * ex + (p.y() - edge.from.y()) * ey) / (ex * ex + ey * ey);
  const Eigen::Vector2d on_edge(edge.from.x() + t * ex, edge.from.y() + t * ey);
  // Far off that edge (a near tie in the choice of edge): leave it.
  return (on_edge - p).squaredNorm() < 1e-6 * (ex * ex + ey * ey) ? on_edge : p;
}
/// A face manifold's points: the reference face on `ref`, the clip points on `inc`.
inline void facePoints(const b2Manifold &m, const PreciseTransform &ref, const b2Shape &ref_shape,
                       const PreciseTransform &inc, const b2Shape &inc_shape,
                       PreciseManifold &out) {
  out.normal = ref.rotate(m.localNormal);
  const Eigen::Vector2d plane = ref.apply(m.localPoint);
  // The reference normal in the incident body's frame.
  const Eigen::Vector2d normal_inc(inc.cos * out.normal.x() + inc.sin * out.normal.y(),
                                   -inc.sin * out.normal.x() + inc.cos * out.normal.y());
  const IncidentEdge edge = incidentEdge(inc_shape, normal_inc);
  for (int i = 0; i < m.pointCount; ++i) {
    const Eigen::Vector2d clip = inc.apply(onIncidentEdge(edge, m.points[i].localPoint));
    const Eigen::Vector2d on_ref =
        clip + (ref_shape.m_radius - (clip - plane).dot(out.normal)) * out.normal;
    const Eigen::Vector2d on_inc = clip - inc_shape.m_radius * out.normal;
    out.points[i] = 0.5 * (on_ref + on_inc);
    out.separations[i] = (on_inc - on_ref).dot(out.normal);
  }
}

inline PreciseManifold preciseManifold(const b2Manifold &m, const PreciseTransform &xf_a,
                                       const b2Shape &shape_a, const PreciseTransform &xf_b,
                                       const b2Shape &shape_b) {
  PreciseManifold out;
  if (m.pointCount == 0) return out;
  switch (m.type) {
  case b2Manifold::e_circles: {
    const Eigen::Vector2d a = xf_a.apply(m.localPoint), b = xf_b.apply(m.points[0].localPoint);
    out.normal =
        (b - a).norm() > 1e-12 ? Eigen::Vector2d((b - a).normalized()) : Eigen::Vector2d(1.0, 0.0);
    const Eigen::Vector2d ca = a + shape_a.m_radius * out.normal,
                          cb = b - shape_b.m_radius * out.normal;
    out.points[0] = 0.5 * (ca + cb);
    out.separations[0] = (cb - ca).dot(out.normal);
    break;
  }
  case b2Manifold::e_faceA:
    facePoints(m, xf_a, shape_a, xf_b, shape_b, out);
    break;
  case b2Manifold::e_faceB:
    facePoints(m, xf_b, shape_b, xf_a, shape_a, out);
    out.normal = -out.normal; // Box2D's convention: from A to B
    break;
  }
  return out;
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
