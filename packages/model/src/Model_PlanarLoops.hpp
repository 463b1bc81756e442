#pragma once
/// \file Model_PlanarLoops.hpp
/// Loop joints of planar mechanisms: the constraint rows that repeat the tree.
///
/// Where every tree joint from the ground to both bodies of a loop joint
/// turns about one world direction n or slides across it (revolute about n,
/// prismatic across n, planar joints in the plane of n, welds), the tree
/// alone keeps both bodies moving in the plane: their relative twist lies in
/// the planar motions A = {[w n; v] : v . n = 0} at every configuration, the
/// turns about in-plane axes and the slide along n included. Of the loop
/// joint's 6 - nu constraint rows (chi, eq. 32; row space R = P^perp) those
/// in R ∩ A^perp then vanish on every motion the tree allows: their rows of
/// Gamma are zero when both bodies' subchains hang from the ground, and
/// combinations of the tree cuts' rows otherwise. Gamma keeps the rest,
/// K = Pi_R A (Pi_R the orthogonal projector onto R): two rows for a
/// revolute about n or a spherical joint, three for a weld, and so on,
/// instead of the five, three or six that the solver would otherwise form,
/// turn and drop by rank tests in every solve (CutJoint_Redundancy.hpp).
/// The dropped rows' violation cannot change under planar motion; it is
/// measured once, at the neutral configuration, and a loop joint off its
/// plane (more than 1e-10 rad or m) keeps every row.
///
/// Decided once when the model is built (ModelBuilder::build(),
/// ModelBuilder::setPlanarLoopRows()), recorded in LoopJoint::rows,
/// LoopJoint::plane and LoopJoint::planeMotions; the kept rows are formed
/// in every evaluation by planarLoopRows(), in the child body's frame, so
/// that they turn with it and keep their order and sign (warm starts see
/// continuous loads).
#include "Model_Model.hpp"

namespace catena::model {

/// Writes the kept rows of loop joint l (l.planar(): l.rows < 6 - nu)
/// into chi's first l.rows rows, zeroing the others: the plane's motions
/// named by l.planeMotions (0: the turn about the normal, 1, 2: the slides
/// along plane.col(1), plane.col(2)), taken in the child's frame Rb (its
/// computational frame in world), projected onto the complement of the
/// first nu columns of P (the loop joint's partial velocities at the
/// child's mass center, world) and orthonormalized in that order.
void planarLoopRows(const LoopJoint& l, const Mat3& Rb, const Mat6& P, int nu, Mat6& chi);

}  // namespace catena::model
