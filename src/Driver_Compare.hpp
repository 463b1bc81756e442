#pragma once
/// \file Driver_Compare.hpp
/// `catena compare`: what one solver configuration did along the reference
/// trajectory, and the table, CSV and plot made of the results
/// (Driver_CompareReport.cpp).
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "Decks_Compare.hpp"

namespace catena::driver {

struct ConfigurationResult {
  enum class Status { Ok, Failed, Skipped };
  const decks::SolverConfiguration* config = nullptr;
  Status status = Status::Ok;
  std::string message;          ///< why it failed or was skipped
  int subchains = 0, rows = 0;  ///< of its cut set; rows of Gamma
  long long evaluations = 0;    ///< evaluations completed (all of the trajectory unless it failed)
  long long solves = 0, totalIterations = 0;
  int maxIterations = 0;
  double setupSeconds = 0.0;    ///< the first evaluation: graphs, factorization symbolics, preconditioner setup
  double solveSeconds = 0.0;    ///< the Gamma solves of the later evaluations
  double evaluationSeconds = 0.0;  ///< the later evaluations, solves included
  double maxResidual = -1.0;    ///< largest relative residual |Psi - Gamma F_c| / |Psi|; -1: not measured
  double maxQddError = 0.0;     ///< max |qdd - qdd_ref| / max |qdd_ref| over the evaluations completed
  bool timed() const { return evaluations > 1; }  ///< the means below exist

  double meanIterations() const { return solves > 0 ? double(totalIterations) / double(solves) : 0.0; }
  /// means over the evaluations after the first (its setup is in setupSeconds)
  double meanSolveSeconds() const { return evaluations > 1 && rows > 0 ? solveSeconds / double(evaluations - 1) : 0.0; }
  double meanEvaluationSeconds() const { return evaluations > 1 ? evaluationSeconds / double(evaluations - 1) : 0.0; }
};

const char* statusName(ConfigurationResult::Status s);

/// The table on `out`: one line per configuration.
void printTable(std::FILE* out, const std::vector<ConfigurationResult>& results);

/// The same as CSV, one row per configuration (columns in docs/input-decks.md);
/// `path` names `out` in messages.
void writeCsv(std::ostream& out, const std::string& path, const std::vector<ConfigurationResult>& results);

/// scripts/plot_compare.py CSV -o PNG with the Debian python3; throws when it fails.
void plotCsv(const std::string& csv, const std::string& png);

}  // namespace catena::driver
