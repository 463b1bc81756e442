#pragma once
/// \file CutJoint_Band.hpp
/// L D L^T of a symmetric matrix whose lower entries lie within a band of a
/// few sub-diagonals (a chain's Gamma has 2(6 - nu) - 1; a tree's after
/// Reverse Cuthill-McKee, often few), without pivoting: for Gamma where it
/// is positive definite (its pivots tell where it is not). Each column is swept to its envelope only (the
/// last row stored below it, made nondecreasing so that the fill stays
/// inside), right-looking: its outer product over its pivot is taken off
/// the columns after it, updates independent of one another, with no
/// square root and one division on the chain from pivot to pivot. Used by
/// RANK LDLT (CutJoint_Operators) and by the sparse direct solve
/// (CutJoint_SolverSparse). The standard library only: no
/// Trilinos or Eigen here.
#include <algorithm>
#include <vector>

namespace catena::cutjoint {

class BandLdlt {
public:
  /// The widest band factored this way; a wider Gamma goes to a sparse LDL^T.
  static constexpr int kBandLimit = 48;

  /// One stored entry of the lower triangle and where its value is found.
  struct Entry {
    int row = 0, col = 0;  ///< row >= col
    long long place = 0;   ///< index into the values factor() reads
  };

  /// The band of `lower` (the largest row - col). The pattern is laid out
  /// by analyze().
  static int bandOf(const std::vector<Entry>& lower)
  {
    int band = 0;
    for (const Entry& e : lower) band = std::max(band, e.row - e.col);
    return band;
  }

  /// The pattern of an n x n matrix's lower triangle (every diagonal entry
  /// among them or zero), whose band is at most kBandLimit.
  void analyze(int n, const std::vector<Entry>& lower)
  {
    n_ = n;
    band_ = bandOf(lower);
    const int w = band_ + 1;
    places_.assign(static_cast<std::size_t>(n_) * w, -1);
    factor_.assign(places_.size(), 0.0);
    invPivot_.assign(n_, 0.0);
    reach_.assign(n_, 0);
    for (const Entry& e : lower) {
      places_[static_cast<std::size_t>(e.col) * w + (e.row - e.col)] = e.place;
      if (e.col < e.row) reach_[e.col] = std::max(reach_[e.col], e.row);
    }
    for (int j = 0, last = 0; j < n_; ++j) {
      last = std::max({last, j, reach_[j]});
      reach_[j] = last - j;
    }
  }

  /// Factors from `value(place)`. Each pivot is shown to accept(pivot,
  /// largest diagonal entry) first: at the first it refuses, factor()
  /// stops and returns false (the factor is then unusable).
  template <class Values, class Accept>
  bool factor(const Values& value, Accept&& accept)
  {
    double* f = factor_.data();
    for (std::size_t k = 0; k < places_.size(); ++k) f[k] = places_[k] < 0 ? 0.0 : value(places_[k]);
    return factorStored(accept);
  }
  /// The band's storage (stored().size() entries): where factorStored()
  /// finds the matrix, each entry of the lower triangle at slotOf() of its place.
  std::vector<double>& stored() { return factor_; }
  /// For places 0 .. count - 1, the band slot of each (-1: none of the
  /// lower triangle's entries reads it).
  std::vector<int> slotsOfPlaces(long long count) const
  {
    std::vector<int> slot(static_cast<std::size_t>(count), -1);
    for (std::size_t k = 0; k < places_.size(); ++k)
      if (places_[k] >= 0 && places_[k] < count) slot[static_cast<std::size_t>(places_[k])] = static_cast<int>(k);
    return slot;
  }
  /// factor() of the matrix already in stored().
  template <class Accept>
  bool factorStored(Accept&& accept)
  {
    const int w = band_ + 1;
    double* f = factor_.data();
    double largest = 0.0;
    for (int i = 0; i < n_; ++i) largest = std::max(largest, f[static_cast<std::size_t>(i) * w]);
    for (int j = 0; j < n_; ++j) {
      double* cj = f + static_cast<std::size_t>(j) * w;  // cj[0] = D(j), cj[t] = L(j + t, j) once done
      const double pivot = cj[0];
      if (!accept(pivot, largest)) return false;
      const double inv = 1.0 / pivot;
      invPivot_[j] = inv;
      const int m = reach_[j];
      for (int t = 1; t <= m; ++t) {
        double* ct = f + static_cast<std::size_t>(j + t) * w;  // ct[u - t] = A(j + u, j + t)
        const double l = cj[t] * inv;
        for (int u = t; u <= m; ++u) ct[u - t] -= cj[u] * l;
      }
      for (int t = 1; t <= m; ++t) cj[t] *= inv;
    }
    return true;
  }

  /// D(j) of the last factor() that succeeded.
  double pivot(int j) const { return factor_[static_cast<std::size_t>(j) * (band_ + 1)]; }

  /// x <- (L D L^T)^-1 x: L z = x by columns, D^-1 on the way, then L^T by
  /// rows of L^T, which are L's columns (two sums a row).
  void solveInPlace(double* x) const
  {
    const int w = band_ + 1;
    for (int j = 0; j < n_; ++j) {
      const double* cj = factor_.data() + static_cast<std::size_t>(j) * w;
      const double z = x[j];
      x[j] = z * invPivot_[j];
      const int m = reach_[j];
      for (int t = 1; t <= m; ++t) x[j + t] -= cj[t] * z;
    }
    for (int i = n_ - 1; i >= 0; --i) {
      const double* ci = factor_.data() + static_cast<std::size_t>(i) * w;
      const int m = reach_[i];
      double s0 = x[i], s1 = 0.0;
      int t = 1;
      for (; t + 1 <= m; t += 2) {
        s0 -= ci[t] * x[i + t];
        s1 -= ci[t + 1] * x[i + t + 1];
      }
      if (t <= m) s0 -= ci[t] * x[i + t];
      x[i] = s0 + s1;
    }
  }

  int rows() const { return n_; }
  int band() const { return band_; }

private:
  int n_ = 0, band_ = 0;
  std::vector<long long> places_;  ///< (factor_) place of each band entry's value, -1: none
  std::vector<double> factor_;     ///< column by column: D(j) at [j * (band_ + 1)], L(j + t, j) at + t
  std::vector<double> invPivot_;   ///< 1 / D(j)
  std::vector<int> reach_;         ///< column j of L: rows j + 1 ... j + reach_[j] stored
};

}  // namespace catena::cutjoint
