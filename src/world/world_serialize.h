// The fields of a world's state for the state files (record/state_io.h):
// one list per type, used to write and to read.
#pragma once

#include "record/state_io.h"
#include "world/world.h"

namespace rc {

template <class A> void serialize(A &a, Scale &s) {
  a(s.box2d_units_per_metre, s.box2d_mass_per_kg, s.box2d_time_per_second);
}
template <class A> void serialize(A &a, WorldDef &d) {
  a(d.scale, d.gravity_m_per_s2, d.density_kg_per_m3, d.friction, d.time_step_s,
    d.velocity_iterations, d.position_iterations, d.linear_damping_per_s, d.angular_damping_per_s);
}
template <class A> void serialize(A &a, BondGeometry &b) {
  a(b.cell_a, b.cell_b, b.point_m, b.normal);
}
template <class A> void serialize(A &a, ClusterGeometry &g) {
  a(g.shape_name, g.cell_shape, g.diameter_m, g.cell_radius_m, g.cell_centres_m, g.bonds);
}
template <class A> void serialize(A &a, Particle &p) {
  a(p.geometry, p.crack_half_length_m, p.bond_intact);
}
template <class A> void serialize(A &a, Fragment &f) {
  a(f.particle, f.cells, f.bonds, f.alive);
}
template <class A> void serialize(A &a, BodyState &b) {
  a(b.x, b.y, b.angle, b.vx, b.vy, b.spin, b.precise_x, b.precise_y, b.precise_angle);
}
template <class A> void serialize(A &a, BoundaryState &b) {
  a(b.centre_m, b.half_size_m, b.motion, b.friction, b.mass_kg, b.force_y_N, b.body,
    b.slide_impulse[0], b.slide_impulse[1]);
}
template <class A> void serialize(A &a, ImpulseRecord &r) {
  a(r.fixture_a, r.fixture_b, r.feature, r.normal, r.tangent);
}
template <class A> void serialize(A &a, BodyRef &r) {
  a(r.fragment, r.cell, r.boundary);
}
template <class A> void serialize(A &a, ContactPoint &c) {
  a(c.a, c.b, c.point_m, c.normal, c.normal_force_N, c.tangent_force_N, c.friction, c.separation_m);
}
template <class A> void serialize(A &a, WorldState &s) {
  a(s.def, s.particles, s.fragments, s.bodies, s.boundaries, s.impulses, s.contacts,
    s.inverse_time_step_before);
}

} // namespace rc
