#pragma once
/// \file Model_Loads.hpp
/// Applied loads and specified motions: plain descriptions, evaluated by the
/// dynamics package.
#include <string>
#include <vector>

#include "Spatial_Types.hpp"

namespace catena::model {

using spatial::Vec3;

/// A function of time: polynomial sum_j coeff[j] t^j plus amplitude *
/// sin(2 pi frequency t + phase). Used for specified joint motion.
struct TimeFunction {
  std::vector<double> polynomial;  ///< coefficients of 1, t, t^2, ...
  double amplitude = 0.0, frequency = 0.0, phase = 0.0;  ///< [coordinate unit], [Hz], [rad]

  double value(double t) const;
  double rate(double t) const;
  double acceleration(double t) const;
};

/// Piecewise-linear table of a vector against time, held constant outside its range.
struct TimeTable {
  std::vector<double> times;                ///< strictly increasing [s]
  std::vector<std::vector<double>> values;  ///< one row per time, each of the joint's nu entries

  bool empty() const { return times.empty(); }
  /// Interpolated row at time t, added into out (size nu).
  void addInterpolated(double t, double* out) const;
  /// True when t and t2 lie in different linear pieces (a kink between them).
  bool crossesBreakpoint(double t, double t2) const;
};

/// Generalized forces acting along a joint's own speeds (action and reaction
/// between parent and child): spring, damper, constant and tabulated forces.
struct JointLoad {
  double stiffness = 0.0;  ///< per scalar coordinate [N/m] or [N m/rad]
  double damping = 0.0;    ///< per speed [N s/m] or [N m s/rad]
  std::vector<double> restPosition;  ///< spring rest coordinates (nq entries, scalar joints)
  std::vector<double> constant;      ///< constant generalized force (nu entries)
  TimeTable table;                   ///< tabulated generalized force (nu entries per row)

  bool active() const { return stiffness != 0.0 || damping != 0.0 || !constant.empty() || !table.empty(); }
};

/// A constant force and torque on one body, at a point of the body.
struct BodyLoad {
  int body = -1;
  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  Vec3 point = Vec3::Zero();  ///< application point, body frame
  bool inWorldFrame = true;   ///< force/torque components in the world (true) or body frame
};

/// A spring-damper-actuator between a point of body a and a point of body b
/// (body -1 is ground, points then in world coordinates). Tension is positive:
/// it pulls the points together.
struct PointToPointElement {
  std::string name;
  int bodyA = -1, bodyB = -1;
  Vec3 pointA = Vec3::Zero(), pointB = Vec3::Zero();  ///< body frames (world for ground)
  double freeLength = 0.0;  ///< [m]
  double stiffness = 0.0;   ///< [N/m]
  double damping = 0.0;     ///< [N s/m]
  double force = 0.0;       ///< constant actuator tension [N]
};

/// Specified motion of one joint with scalar coordinates: q_i(t) for each coordinate.
struct PrescribedMotion {
  std::vector<TimeFunction> coordinate;  ///< one per coordinate (nq == nu)
};

}  // namespace catena::model
