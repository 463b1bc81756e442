#pragma once
/// \file Dynamics_HybridExchange.hpp
/// What crosses between the processes of one hybrid evaluation, as an
/// interface. HybridDynamics says what goes and when (its HybridPlan, in the
/// order of section II.C); an implementation says how: to which process,
/// under which tag, with which buffers and waits (cutjoint::mpiExchange(),
/// MPI on the communicator it is given). dynamics holds no message protocol.
///
/// Two ways of sharing the evaluation (HybridOptions::distributedState):
/// - replicated: every process holds all of q, v and qdd, forms what its
///   subchains need, and gather() concatenates every process's results;
/// - distributed: each process holds only its subchains' share, and only
///   cut-joint quantities cross, point to point (the send/receive pairs).
/// A replicated evaluation uses the point-to-point messages too where
/// pointToPoint() (base states as soon as they are known).
#include <vector>

#include "Dynamics_BodyKinematics.hpp"

namespace catena::dynamics {

class HybridExchange {
public:
  /// A body's world state (R column by column, o, com, V); a cut joint's
  /// coordinates then speeds; the parent's share of a cut joint's qdd.
  static constexpr int kStateSize = BodyKinematics::kStateSize, kCutStateSize = 13, kShareSize = 6;

  virtual ~HybridExchange() = default;

  /// The process of every subchain (each subchain swept by exactly one).
  virtual const std::vector<int>& ownerOfSubchain() const = 0;
  /// Whether the point-to-point messages below are offered; without them a
  /// replicated evaluation forms every base's motion itself.
  virtual bool pointToPoint() const = 0;
  /// Whether sendPrefix()/receivePrefix() are offered (see there).
  virtual bool parallelPrefix() const = 0;

  /// Replicated results: every process's packet (`mine`, the same size at
  /// every call), concatenated in process order, into `all`. Collective.
  virtual void gather(const std::vector<double>& mine, std::vector<double>& all) = 0;

  /// The world state of the parent body of subchain s's base cut, from the
  /// process of the cut's proximal subchain to that of s. Every send below
  /// returns at once; every receive waits for its message.
  virtual void sendParentState(int s, const double* state) = 0;
  virtual void receiveParentState(int s, double* state) = 0;
  /// A cut joint's coordinates and speeds (kCutStateSize), from the process
  /// of its distal subchain to that of its proximal one (distributed state).
  virtual void sendCutState(int cut, const double* state) = 0;
  virtual void receiveCutState(int cut, double* state) = 0;
  /// The parent's share of a cut joint's qdd (kShareSize, eq. 31), from the
  /// process of its proximal subchain to that of its distal one.
  virtual void sendShare(int cut, const double* share) = 0;
  virtual void receiveShare(int cut, double* share) = 0;
  /// A loop joint's or point-to-point element's body's world state, to the
  /// process of `toSubchain`; received from the process of the body's subchain.
  virtual void sendBodyState(int toSubchain, int body, const double* state) = 0;
  virtual void receiveBodyState(int body, double* state) = 0;
  /// The parallel prefix of the parents' states over the cut tree (pointer
  /// jumping, ceil(log2 D) rounds for a depth of D cuts between processes;
  /// HybridPlan::prefixSteps): round r's partial state for `cut`, to the
  /// process of the cut's proximal subchain, from that of `fromCut`'s.
  virtual void sendPrefix(int round, int cut, const double* state) = 0;
  virtual void receivePrefix(int round, int cut, int fromCut, double* state) = 0;
};

/// How HybridDynamics shares and forms the evaluation (the exchange says
/// what it can carry, these what the caller asks for).
struct HybridOptions {
  /// ask for a distributed state: q, v and qdd then hold only this process's
  /// share (HybridDynamics::distributedState() says whether it was granted:
  /// it needs an exchange with point-to-point messages)
  bool distributedState = false;
  /// sweep every subchain that can in its base's frame
  /// (Dynamics_RelativePoses.hpp), whatever HybridPlan's costs say (tests, benchmarks)
  bool alwaysRelativePoses = false;
};

}  // namespace catena::dynamics
