// The Box2D scale layer: the only place that knows Box2D's units.
//
// Box2D 2.4.1 compiles its tolerances for 1 unit = 1 m (linear slop 5 mm, skin
// 10 mm); an 18 mm cluster would be below its resolution. Box2D therefore works
// in millimetres by default (a 1 mm cell radius is 1 unit). A scene of one
// particle size may instead tie the unit to its cell radius, so that Box2D's
// absolute tolerances scale with the particle and runs at different sizes are
// exactly similar. Mass is scaled too: only a dt^2 matters for quasi-static
// equilibrium, so the Box2D mass per area is a free numerical choice, and the
// forces Box2D reports are converted back with the same factors.
#pragma once

#include <box2d/b2_math.h>

#include <Eigen/Core>

namespace rc {

/// Converts between SI (m, kg per m thickness, N per m thickness, s) and Box2D units.
struct Scale {
  double box2d_units_per_metre = 1000.0; ///< 1000: Box2D length unit = 1 mm
  /// Box2D mass units per kg (per metre of thickness). A numerical choice: mass
  /// scaling leaves quasi-static answers unchanged.
  double box2d_mass_per_kg = 1.0;
  /// Box2D time units per second of numerical time (not creep time).
  double box2d_time_per_second = 1.0;

  /// Smallest cell radius, in Box2D units, that the millimetre unit serves:
  /// the 5 mm particle's (r = D/18 = 0.28 mm), the smallest of the shipped
  /// gradings at sample.scale = 1.
  static constexpr double kSmallestCellUnits = 5.0 / 18.0;

  /// A scene of many sizes: the millimetre unit, unless its smallest cell is
  /// below kSmallestCellUnits; then a unit that puts that cell at
  /// kSmallestCellUnits. Box2D's tolerances are absolute (skin 0.01 unit,
  /// slop 0.005, AABB margin 0.1): a 0.5-1 mm grading, or sample.scale 0.05,
  /// would have cells of 0.03 units or less, inside the skin and margin, so
  /// that every cell pairs with hundreds and a preparation step crawls.
  static Scale forSmallestCellRadius(double cell_radius_m) {
    Scale scale;
    if (scale.toBox2dLength(cell_radius_m) < kSmallestCellUnits)
      scale.box2d_units_per_metre = kSmallestCellUnits / cell_radius_m;
    return scale;
  }

  /// The scale whose length unit is the given cell radius (1 unit = r).
  static Scale perCellRadius(double cell_radius_m) {
    Scale scale;
    scale.box2d_units_per_metre = 1.0 / cell_radius_m;
    return scale;
  }

  /// This scale for a scene with every length times factor: the same Box2D
  /// numbers for an exactly similar scene (a scaled copy of a specimen).
  Scale lengthsTimes(double factor) const {
    Scale scale = *this;
    scale.box2d_units_per_metre /= factor;
    return scale;
  }

  double toBox2dLength(double length_m) const { return length_m * box2d_units_per_metre; }
  double toMetres(double length_box2d) const { return length_box2d / box2d_units_per_metre; }
  b2Vec2 toBox2d(const Eigen::Vector2d &point_m) const {
    return b2Vec2(float(toBox2dLength(point_m.x())), float(toBox2dLength(point_m.y())));
  }
  Eigen::Vector2d toMetres(const b2Vec2 &point_box2d) const {
    return {toMetres(double(point_box2d.x)), toMetres(double(point_box2d.y))};
  }
  /// Box2D density (mass per mm^2) for a solid of density kg/m^3 and unit thickness.
  double toBox2dDensity(double density_kg_per_m3) const {
    return density_kg_per_m3 * box2d_mass_per_kg / (box2d_units_per_metre * box2d_units_per_metre);
  }
  /// Box2D force unit = mass * mm / time^2.
  double newtonsPerBox2dForce() const {
    return 1.0 / (box2d_mass_per_kg * box2d_units_per_metre) *
           (box2d_time_per_second * box2d_time_per_second);
  }
  double toNewtons(double force_box2d) const { return force_box2d * newtonsPerBox2dForce(); }
  double toBox2dForce(double force_N) const { return force_N / newtonsPerBox2dForce(); }
  Eigen::Vector2d toNewtons(const b2Vec2 &force_box2d) const {
    return {toNewtons(double(force_box2d.x)), toNewtons(double(force_box2d.y))};
  }
};

} // namespace rc
