#pragma once
/// \file Dynamics_Hybrid.hpp
/// The hybrid direct/iterative method (paper section II.B-C): subchains swept
/// by the O(n) recursion, coupled through the loads of the cut joints, which
/// solve Gamma F_c = Psi (eqs. 31-35).
///
/// Per subchain, after the triangularization (eqs. 14-22), only what Gamma
/// needs is formed at its handles (the bodies cut loads act on: a floating
/// base, and the parents of distal cuts): for each handle h and each body k
/// on the path from h to the subchain's base, V^h_k = P_k^T W^h_k with W^h_k
/// the composite triangularization operator from h down to k (eq. 17). They
/// give the handles' compliance Lambda_{hh'} = sum_k V^h_k^T M_kk^-1 V^h'_k,
/// their accelerations without cut loads A0_h = A_t,h + sum_k V^h_k^T M_kk^-1 u_k,
/// and the back-substitution of the loads into qdd (u_k += V^h_k f_h, the
/// zeta of eqs. 27-30) in one base-to-tip sweep.
///
/// With G_c the map from cut c's load measure numbers lambda_c (F = chi^T
/// lambda on the child, its reaction on the parent) to the loads on the
/// handles, Gamma = sum_subchains G^T Lambda G (= C M^-1 C^T) and
/// Psi_c = chi_c kappa_c - sum G_c^T A0, kappa_c being the velocity-product
/// acceleration of the cut joint (eq. 33).
#include <functional>
#include <memory>
#include <vector>

#include "Dynamics_Evaluator.hpp"
#include "Dynamics_SubchainData.hpp"
#include "Model_CutSet.hpp"

namespace catena::dynamics {

using model::CutSet;

/// Geometry of one cut joint at the current state (eqs. 31-33).
struct CutKinematics {
  int nu = 0, rows = 0;
  Mat6 P;        ///< partial velocities of the cut joint at the child's mass center, world (6 x nu)
  Mat6 chi;      ///< orthogonal complement, chi P = 0, orthonormal rows (rows x 6), eq. (32)
  Shift S;       ///< parent mass center to child mass center (eq. 6)
  Vec6 kappa;    ///< velocity-product part of the child's acceleration relative to the parent
};

/// The values of Gamma and Psi that the subchains of one process contribute;
/// blocks with the same (row, column) cut add up.
struct CutSystemValues {
  struct Block {
    int rowCut = 0, colCut = 0;
    Mat6 value;  ///< rows(rowCut) x rows(colCut) used
  };
  std::vector<Block> gamma;
  struct Rhs {
    int cut = 0;
    Vec6 value;  ///< rows(cut) used
  };
  std::vector<Rhs> psi;
};

/// Solves Gamma F_c = Psi. The Trilinos (Tpetra, Belos, Ifpack2, Amesos2)
/// implementation lives in the cutjoint package; DenseCutSolver here.
class CutSystemSolver {
public:
  virtual ~CutSystemSolver() = default;
  /// \param[in] t time of the evaluation, for warm starts
  /// \param[in] discontinuity the applied loads jumped since the last solve
  ///   (earlier solutions predict nothing)
  /// \param[in,out] lambda the rowCount() load measure numbers: on return,
  ///   every row of a cut that touches this process's subchains
  virtual void solve(const CutSet& cuts, const CutSystemValues& values, double t, bool discontinuity,
                     std::vector<double>& lambda) = 0;
};

/// Assembles Gamma and Psi densely on one process.
void assembleDense(const CutSet& cuts, const CutSystemValues& values, Eigen::MatrixXd& gamma,
                   Eigen::VectorXd& psi);

/// Dense LDL^T of the whole Gamma: exact, for small systems and tests.
class DenseCutSolver : public CutSystemSolver {
public:
  void solve(const CutSet& cuts, const CutSystemValues& values, double t, bool discontinuity,
             std::vector<double>& lambda) override;
};

/// Wall time spent in the phases of HybridDynamics::accelerations(), summed
/// over the calls made while phase timing is on. The benchmarks emulate
/// parallel runs from it (bench/README.md, Fig. 5).
struct HybridPhaseTimes {
  double kinematicsNs = 0.0;        ///< kinematics of all bodies, applied loads, cut geometry (every process)
  double sweepNs = 0.0;             ///< owned subchains: triangularization, handles, Gamma/Psi blocks
  double solveNs = 0.0;             ///< Gamma F_c = Psi (eq. 35)
  double backSubstitutionNs = 0.0;  ///< owned subchains: qdd with the cut loads (eqs. 23-30)
  double gatherNs = 0.0;            ///< the cut joints' qdd (eq. 31) and the process sum
  long long calls = 0;
};

class HybridDynamics : public DynamicsEvaluator {
public:
  /// Sums a vector over all processes in place (MPI_Allreduce); serial runs
  /// leave it empty.
  using ProcessSum = std::function<void(std::vector<double>&)>;

  /// \param owned subchains this process sweeps (empty: all of them). Every
  ///   process still forms the kinematics of all bodies; qdd and the driving
  ///   forces come back complete on every process through `sum`.
  HybridDynamics(const Model& m, const CutSet& cuts, CutSystemSolver& solver,
                 std::vector<int> owned = {}, ProcessSum sum = {});
  ~HybridDynamics() override;

  void accelerations(double t, const double* q, const double* v, double* qdd) override;
  const BodyKinematics& kinematics() const override { return kin_; }
  const std::vector<double>& drivingForces() const override { return drive_; }

  const CutSet& cutSet() const { return cuts_; }
  /// F_c of the last call: the load measure numbers, rowCount() entries.
  const std::vector<double>& cutLoads() const { return lambda_; }
  /// The constraint load on the child of cut c, world, about its mass center: chi^T lambda_c.
  Vec6 cutLoad(int c) const;
  const CutSystemValues& systemValues() const { return values_; }
  const CutKinematics& cutKinematics(int c) const { return cutKin_[c]; }
  /// Starts (or stops) summing phaseTimes() from zero; off by default, as
  /// it reads the clock five times per call.
  void setPhaseTiming(bool on);
  const HybridPhaseTimes& phaseTimes() const { return phaseTimes_; }

private:
  struct Handles;
  void formCutKinematics();
  void applyCutJointLoads();
  void formHandles(double t, int s);
  void contribute(int s);
  void backSubstitute(double t, int s);

  const Model& model_;
  CutSet cuts_;
  CutSystemSolver& solver_;
  std::vector<int> owned_;
  ProcessSum sum_;
  std::vector<bool> isOwned_;
  BodyKinematics kin_;
  AppliedLoads loads_;
  std::vector<SubchainData> data_;      ///< per subchain (only owned ones are swept)
  std::vector<Handles> handles_;        ///< per subchain
  std::vector<CutKinematics> cutKin_;   ///< per cut
  CutSystemValues values_;
  std::vector<double> lambda_, drive_;
  std::vector<double> gather_;  ///< [qdd (nv); drive (nv); per cut: child side, parent side (12); F_c]
  double lastTime_ = 0.0;
  bool solvedOnce_ = false;
  bool timePhases_ = false;
  HybridPhaseTimes phaseTimes_;
};

}  // namespace catena::dynamics
