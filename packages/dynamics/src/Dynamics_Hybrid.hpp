#pragma once
/// \file Dynamics_Hybrid.hpp
/// The hybrid direct/iterative method (paper section II.B-C): subchains swept
/// by the O(n) recursion, coupled through the loads of the cut joints, which
/// solve Gamma F_c = Psi (eqs. 31-35). Per subchain only what Gamma needs is
/// formed, at its handles (the bodies cut loads act on): their compliance
/// Lambda, their accelerations without cut loads A0, and the back-substitution
/// of the loads into qdd (the zeta of eqs. 27-30); Gamma = sum G^T Lambda G
/// (= C M^-1 C^T) and Psi_c = chi_c kappa_c - sum G_c^T A0 (eq. 33).
/// Loop-closing joints are cut joints whose child is any body; their Psi
/// rows carry Baumgarte's stabilization terms.
///
/// HybridDynamics carries out, on one process of several, what its
/// HybridPlan decides, with the messages of a HybridExchange. The steps are
/// in Dynamics_HybridHandles.hpp, the serial reference in
/// Dynamics_HybridReference.hpp; docs/hybrid.md maps the code to the paper.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "Dynamics_CutSystem.hpp"
#include "Dynamics_Evaluator.hpp"
#include "Dynamics_HybridExchange.hpp"
#include "Dynamics_HybridPlan.hpp"
#include "Dynamics_LoopJoint.hpp"
#include "Dynamics_PathState.hpp"
#include "Dynamics_SubchainData.hpp"
#include "Model_CutSet.hpp"

namespace catena::dynamics {

using model::CutSet;
struct SubchainHandles;

/// Wall time spent in the phases of HybridDynamics::accelerations(), summed
/// over the calls made while phase timing is on. The benchmarks emulate
/// parallel runs from it (bench/README.md, Fig. 5).
struct HybridPhaseTimes {
  double kinematicsNs = 0.0;        ///< kinematics of the subchains this process needs, applied loads, cut geometry
  double sweepNs = 0.0;             ///< owned subchains: triangularization, handles, Gamma/Psi blocks
  double solveNs = 0.0;             ///< Gamma F_c = Psi (eq. 35)
  double backSubstitutionNs = 0.0;  ///< owned subchains: qdd with the cut loads (eqs. 23-30)
  double baseStateNs = 0.0;         ///< waiting for (and forwarding) floating bases' parent states
  double gatherNs = 0.0;            ///< the cut joints' qdd shares (eq. 31) and the exchange of every process's results
  long long calls = 0;
};

class HybridDynamics : public DynamicsEvaluator {
public:
  static constexpr int kBaseStateSize = HybridExchange::kStateSize;
  /// The costs that choose how a subchain whose proximal neighbour another
  /// process sweeps forms its motion (HybridPlan, which decides).
  static constexpr double kRelativePoseCost = HybridPlan::kRelativePoseCost,
                          kProximalPoseCost = HybridPlan::kProximalPoseCost;

  /// \param owned subchains this process sweeps (none given: all of them; an
  ///   empty list: none, as on a rank with more ranks than subchains).
  /// \param exchange what crosses between the processes (none: one process
  ///   sweeps everything): every process's results gathered, so that qdd and
  ///   the driving forces come back complete on every process, and where it
  ///   offers them point-to-point messages, base states as soon as they are
  ///   known; with `options.distributedState` a distributed state, each
  ///   process reading and writing only ownedBodies()' entries of q, v, qdd.
  ///   Kept for the object's lifetime.
  /// What each process forms and sends is its HybridPlan (plan()); the
  /// decisions and the measurements behind them are in docs/hybrid.md.
  HybridDynamics(const Model& m, const CutSet& cuts, CutSystemSolver& solver,
                 std::optional<std::vector<int>> owned = std::nullopt,
                 std::shared_ptr<HybridExchange> exchange = nullptr, HybridOptions options = {});
  ~HybridDynamics() override;

  void accelerations(double t, const double* q, const double* v, double* qdd) override;
  /// All bodies' kinematics of the last call; on a process that needs only
  /// some subchains, the others are formed here, on the first call after
  /// each evaluation (for output, energies). With a distributed state, only
  /// the bodies of this process's subchains and its distal neighbours' bases.
  const BodyKinematics& kinematics() const override;
  const std::vector<double>& drivingForces() const override { return drive_; }

  const CutSet& cutSet() const { return cuts_; }
  /// F_c of the last call: the load measure numbers, rowCount() entries
  /// (with a distributed state, current only in the rows of the cuts this
  /// process's subchains touch).
  const std::vector<double>& cutLoads() const { return lambda_; }
  /// The constraint load on the child of cut c, world, about its mass center: chi^T lambda_c.
  Vec6 cutLoad(int c) const;
  const CutSystemValues& systemValues() const { return values_; }
  /// How many of this process's subchains have their poses formed relative to their base.
  int relativePoseSubchains() const;
  /// How many of their bases' parents' states this process forms from their paths (Dynamics_PathState.hpp).
  int pathStates() const { return static_cast<int>(pathStates_.size()); }
  /// Whether the state is distributed (see the constructor).
  bool distributedState() const { return plan_.distributed; }
  /// The bodies of this process's subchains, ascending: the share of the
  /// state it integrates when the state is distributed.
  std::vector<int> ownedBodies() const;
  /// The cut joints whose rows of F_c this process owns (its subchains are
  /// their distal ones): where each row's value is current with a
  /// distributed state.
  const std::vector<int>& ownedRowCuts() const { return plan_.ownedRowCuts; }
  const CutKinematics& cutKinematics(int c) const { return cutKin_[c]; }
  /// Starts (or stops) summing phaseTimes() from zero; off by default, as
  /// it reads the clock five times per call.
  void setPhaseTiming(bool on);
  const HybridPhaseTimes& phaseTimes() const { return phaseTimes_; }

  /// Stabilization of the loop-closing joints' drift (default: none).
  void setBaumgarte(const BaumgarteGains& gains) { baumgarte_ = gains; }
  /// Largest loop-constraint violations of the last call: |chi e| [rad, m]
  /// and |chi V_rel| [rad/s, m/s] over the loop joints this process's
  /// subchains touch (0 without loops).
  double positionViolation() const;
  double velocityViolation() const;

  /// What this process forms and sends (decided at construction).
  const HybridPlan& plan() const { return plan_; }

private:
  using Handles = SubchainHandles;
  /// What is inconsistent in the workspace, or empty (the check at the top
  /// of each evaluation with CATENA_CHECKS, Spatial_Assert.hpp).
  std::string check() const;
  /// The applied loads this process needs (with a distributed state, its
  /// distal neighbours' cut joints' from their states by message), the cut
  /// joints' geometry and loads; Gamma and Psi emptied for the sweeps.
  void formLoads(double t, const double* q, const double* v);
  void formCutKinematics();
  void applyCutJointLoads();
  /// Gamma F_c = Psi (eq. 35) into lambda_, warm-started unless a tabulated
  /// joint force kinked since the last solve.
  void solveCutLoads(double t);
  void sweep(double t, int s);
  /// Of a subchain swept in its base's frame: what needs no velocities,
  /// before its base's state arrives; its motion, after; and its handles'
  /// blocks, or an acceleration of it, turned into world.
  void startInBaseFrame(int s, const double* q, const double* v);
  void motionInBaseFrame(int s, const double* q, const double* v);
  void rotateHandleBlocksToWorld(int s);
  Vec6 toWorld(int s, const Vec6& x) const;
  void receiveBaseStates(const double* q, const double* v);
  /// One subchain's base state by message, in its base's frame: its world
  /// motion, its distal cuts' parents' states sent on, the distal bases.
  void receiveBaseStateInBaseFrame(int s, const double* q, const double* v);
  void sendBaseState(int to, int parentBody);
  /// Kinematics and the exchange's messages with a distributed state
  /// (Dynamics_HybridDistributed.cpp): subchains in order, proximal first.
  void distributedKinematics(const double* q, const double* v);
  /// The kinematics of cut c's distal base, which another process sweeps, for
  /// the cut's geometry: from its cut joint's state by message where the
  /// state is distributed.
  void formDistalBase(int c, const double* q, const double* v);
  /// qdd and the driving forces of the owned speeds, the cut joints' from
  /// both sides' shares.
  void distributedResults(double* qdd);
  /// Without: the kinematics this process needs, with the exchange's point-to-point messages,
  /// and every process's results gathered (MPI_Allgatherv) into all of qdd.
  void replicatedKinematics(const double* q, const double* v);
  void gatherResults(double* qdd);
  void phaseEnds(double& sumNs);
  void formCutJointShares();
  /// One owned subchain's section of a packet, appended to packet_ (Pack) or
  /// read from `cursor` into qdd, the driving forces and F_c (Unpack): both
  /// follow this one layout; Local puts into qdd what Unpack would, from the
  /// subchain's own results (one process: no packet).
  enum class Transfer { Pack, Unpack, Local };
  void transferSection(int s, Transfer mode, const double*& cursor, double* qdd);

  const Model& model_;
  CutSet cuts_;
  CutSystemSolver& solver_;
  std::shared_ptr<HybridExchange> exchange_;
  const HybridPlan plan_;
  mutable BodyKinematics kin_;
  AppliedLoads loads_;
  mutable std::vector<SubchainData> data_;  ///< per subchain (only owned ones are swept)
  /// the kinematics of the subchains swept in their base's frame
  /// (plan_.relativePoses) in that frame (poses, absolute twists); their
  /// data_ are in that frame too
  mutable BodyKinematics rel_;
  /// the parents of owned subchains' bases that another process sweeps:
  /// their state straight from their paths' coordinates, without waiting
  /// for that process's message (which then gives the cut's geometry)
  std::vector<BodyPathState> pathStates_;
  /// with a distributed state: the cuts from an owned subchain to another
  /// process's, with their parents' states from the owned base's (formed
  /// and sent before the sweep) and that state, kept to form the distal base
  /// from the same bits on both sides
  struct RemoteDistal {
    int cut;
    BodyPathState path;
    double state[kBaseStateSize];
  };
  std::vector<std::vector<RemoteDistal>> remoteDistal_;  ///< per subchain
  /// the parallel prefix's partial states (HybridExchange::sendPrefix), kStateSize
  /// per cut (only the cuts held here)
  std::vector<double> partial_, nextPartial_;
  BodyKinematics prefixKin_;  ///< scratch: the prefix paths' start bodies at the identity
  /// the parents' states of the owned subchains' cuts to other processes by the prefix, and sent on
  void prefixParentStates(const double* q, const double* v);
  /// the cut joints' q and v received from their distal processes (model
  /// layout, only those entries)
  std::vector<double> ghostQ_, ghostV_;
  mutable bool kinComplete_ = true;
  std::vector<double> lastQ_, lastV_;  ///< the state of the last call, for kinematics() (when !plan_.needsAll)
  std::vector<Handles> handles_;        ///< per subchain
  std::vector<CutKinematics> cutKin_;   ///< per cut
  CutSystemValues values_;
  std::vector<double> lambda_, drive_;
  /// This process's packet: [owned subchain count, their ids; per owned
  /// subchain: qdd of its own speeds, their driving forces (with specified
  /// motion only), F_c rows and the child's share of qdd of its base cut,
  /// the parent's share of qdd of each of its distal cuts]; and all packets
  std::vector<double> packet_, packets_;
  /// per subchain: the model speed of each of its own speeds (a floating
  /// base's 6 left out), and whether they are one contiguous run
  std::vector<std::vector<int>> speedOf_;
  std::vector<char> contiguous_;
  struct CutShares {
    Eigen::Matrix<double, 6, 1> child, parent;  ///< each side's part of the cut joint's qdd (eq. 31)
  };
  std::vector<CutShares> shares_;  ///< per cut
  bool hasPrescribed_ = false;
  std::vector<int> tabulated_;  ///< joints with time-tabulated forces (their kinks reset the warm start)
  BaumgarteGains baumgarte_;
  double lastTime_ = 0.0;
  bool solvedOnce_ = false;
  bool timePhases_ = false;
  std::chrono::steady_clock::time_point mark_;
  HybridPhaseTimes phaseTimes_;
};

}  // namespace catena::dynamics
