#pragma once
/// \file Peer_FourBar.hpp
/// A planar four-bar linkage for comparing closed-loop dynamics with a peer
/// engine (Peer_SimbodyFourBar.cpp), and its assembly: a state that closes
/// the loop, from the crank angle and rate.
///
/// Geometry, all in the world xy plane, every joint a revolute about world z:
///   ground pivots A = (0, 0, 0) and D = (groundLength, 0, 0);
///   crank   A -> B, hinged to ground at A;
///   coupler B -> C, hinged to the crank's tip;
///   rocker  C -> D, hinged to the coupler's tip; its tip is held at D by the
///   loop-closing joint (the cut joint).
/// Each link's frame has its origin at its inboard joint and its x axis along
/// the link; the mass center is at (length/2, 0, 0) and the central inertia
/// is diag(principalMoments) in link axes.
/// Coordinates q = relative joint angles (crank to ground, coupler to crank,
/// rocker to coupler), qdot their rates; absolute link angles are the partial
/// sums phi_1 = q_1, phi_2 = q_1 + q_2, phi_3 = q_1 + q_2 + q_3.
#include <array>
#include <cmath>
#include <stdexcept>

#include "Peer_Engine.hpp"

namespace catena::bench::peers {

struct FourBarLink {
  double length = 1.0;                 ///< [m]
  double mass = 1.0;                   ///< [kg]
  Vec3d principalMoments{0.1, 0.1, 0.1};  ///< central, link axes [kg m^2]
};

struct FourBar {
  double groundLength = 1.0;           ///< |AD| [m]
  std::array<FourBarLink, 3> links{};  ///< crank, coupler, rocker
  Vec3d gravity{0.0, -9.81, 0.0};      ///< world frame [m/s^2]
};

struct FourBarState {
  std::array<double, 3> q{}, qdot{};   ///< relative joint angles [rad] and rates [rad/s]
};

/// The loop-closing state with crank angle `crankAngle` and rate
/// `crankRate`, with C on the left of the directed line B -> D (for the
/// default crank-rocker that is the "elbow up" branch). Throws
/// std::invalid_argument where the links cannot close at that crank angle.
inline FourBarState assembleFourBar(const FourBar& fb, double crankAngle, double crankRate)
{
  const double a = fb.links[0].length, b = fb.links[1].length, c = fb.links[2].length;
  const double Bx = a * std::cos(crankAngle), By = a * std::sin(crankAngle);
  const double dx = fb.groundLength - Bx, dy = -By, d = std::hypot(dx, dy);
  if (d > b + c || d < std::abs(b - c))
    throw std::invalid_argument("four-bar: links do not close at crank angle " + std::to_string(crankAngle));
  // C: intersection of the circles |C - B| = b and |C - D| = c
  const double ux = dx / d, uy = dy / d;
  const double along = (d * d + b * b - c * c) / (2.0 * d), h = std::sqrt(b * b - along * along);
  const double Cx = Bx + along * ux - h * uy, Cy = By + along * uy + h * ux;
  const double phi1 = crankAngle, phi2 = std::atan2(Cy - By, Cx - Bx);
  const double phi3 = std::atan2(-Cy, fb.groundLength - Cx);
  FourBarState s;
  s.q = {phi1, phi2 - phi1, phi3 - phi2};
  // the tip of the rocker stays at D: sum_i L_i phi_i' n_i = 0, n_i = (-sin phi_i, cos phi_i)
  const double r1 = -a * crankRate * -std::sin(phi1), r2 = -a * crankRate * std::cos(phi1);
  const double m11 = -b * std::sin(phi2), m12 = -c * std::sin(phi3);
  const double m21 = b * std::cos(phi2), m22 = c * std::cos(phi3);
  const double det = m11 * m22 - m12 * m21;
  const double w2 = (r1 * m22 - m12 * r2) / det, w3 = (m11 * r2 - m21 * r1) / det;
  s.qdot = {crankRate, w2 - crankRate, w3 - w2};
  return s;
}

/// The crank-rocker of the tests (Grashof: the crank turns all the way round).
inline FourBar crankRockerExample()
{
  FourBar fb;
  fb.groundLength = 1.0;
  fb.links[0] = {0.4, 0.7, {0.01, 0.02, 0.015}};
  fb.links[1] = {1.1, 1.3, {0.02, 0.15, 0.14}};
  fb.links[2] = {0.9, 0.9, {0.01, 0.07, 0.065}};
  return fb;
}

/// What an engine returns for the four-bar at one state.
struct FourBarDynamics {
  std::array<double, 3> qdd{};  ///< relative joint accelerations [rad/s^2]
  /// Force the loop-closing joint exerts on the rocker's tip, world frame [N].
  /// The z component is statically indeterminate in a planar loop (every hinge
  /// already holds the links in the plane); Simbody returns its minimum-norm
  /// value, zero.
  Vec3d loopForceOnRocker{};
  /// The engine's own Lagrange multipliers of the loop constraint (Simbody:
  /// Constraint::Ball::getMultipliers, its sign and frame conventions).
  Vec3d multipliers{};
  /// Largest |acceleration error| of the loop point after the solve [m/s^2].
  double accelerationError = 0.0;
};

/// The four-bar in Simbody: three MobilizedBody::Pin and a Constraint::Ball
/// between the rocker's tip and ground point D; realize(Stage::Acceleration).
/// \pre `state` closes the loop (assembleFourBar); it is used as given, not projected.
FourBarDynamics simbodyFourBarDynamics(const FourBar& fb, const FourBarState& state);

}  // namespace catena::bench::peers
