// The results of `catena compare` as a table, a CSV file and a plot.
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "Driver_Commands.hpp"
#include "Driver_Compare.hpp"

extern char** environ;

namespace catena::driver {

namespace {

using Status = ConfigurationResult::Status;

std::string number(const char* fmt, double x)
{
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

std::string holdText(const decks::SolverConfiguration& c) { return c.iterative() ? std::to_string(c.holdOrder) : "-"; }

// the cells of one row, formatted for people (the CSV keeps full precision)
std::vector<std::string> cells(const ConfigurationResult& r)
{
  const decks::SolverConfiguration& c = *r.config;
  const bool ran = r.status != Status::Skipped && r.evaluations > 0;
  const bool iterative = ran && r.solves > 0 && c.iterative();
  return {c.name,
          c.solver,
          c.preconditionerName,
          holdText(c),
          c.cutMethod,
          std::to_string(r.subchains),
          std::to_string(r.rows),
          iterative ? number("%.2f", r.meanIterations()) : "-",
          iterative ? std::to_string(r.maxIterations) : "-",
          r.timed() && r.rows > 0 ? number("%.1f", 1e6 * r.meanSolveSeconds()) : "-",
          r.timed() ? number("%.1f", 1e6 * r.meanEvaluationSeconds()) : "-",
          ran && r.maxResidual >= 0.0 ? number("%.1e", r.maxResidual) : "-",
          ran ? number("%.1e", r.maxQddError) : "-",
          statusName(r.status)};
}

std::string csvField(const std::string& s)
{
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace

const char* statusName(Status s)
{
  switch (s) {
    case Status::Ok: return "ok";
    case Status::Failed: return "FAILED";
    case Status::Skipped: return "skipped";
  }
  return "";
}

void printTable(std::FILE* out, const std::vector<ConfigurationResult>& results)
{
  const std::vector<std::string> head = {"configuration", "solver", "precond", "hold", "cuts", "subch", "rows",
                                         "its mean", "its max", "solve us", "eval us", "max resid", "qdd error",
                                         "status"};
  std::vector<std::vector<std::string>> rows = {head};
  for (const ConfigurationResult& r : results) rows.push_back(cells(r));
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& row : rows)
    for (std::size_t j = 0; j < row.size(); ++j) width[j] = std::max(width[j], row[j].size());
  // text columns left-aligned, numbers right-aligned
  const std::size_t firstNumber = 5, statusColumn = head.size() - 1;
  for (const auto& row : rows) {
    for (std::size_t j = 0; j < row.size(); ++j) {
      const bool left = j < firstNumber || j == statusColumn;
      const int w = j == statusColumn ? 0 : static_cast<int>(width[j]);  // no trailing blanks
      std::fprintf(out, left ? "%s%-*s" : "%s%*s", j ? "  " : "", w, row[j].c_str());
    }
    std::fputc('\n', out);
  }
  for (const ConfigurationResult& r : results)
    if (!r.message.empty()) std::fprintf(out, "%s %s: %s\n", r.config->name.c_str(), statusName(r.status), r.message.c_str());
  std::fprintf(out, "its: iterations per Gamma solve; solve/eval us: mean wall time per solve / per evaluation after "
                    "the first (setup); qdd error: max |qdd - qdd_ref| / max |qdd_ref|\n");
}

void writeCsv(std::ostream& f, const std::string& path, const std::vector<ConfigurationResult>& results)
{
  f << "configuration,solver,preconditioner,hold_order,cuts,subchains,gamma_rows,evaluations,solves,"
       "mean_iterations,max_iterations,setup_time_s,mean_solve_time_s,mean_evaluation_time_s,"
       "max_relative_residual,max_qdd_error,status,message\n";
  f.precision(9);
  for (const ConfigurationResult& r : results) {
    const decks::SolverConfiguration& c = *r.config;
    const bool ran = r.status != Status::Skipped && r.evaluations > 0;
    f << csvField(c.name) << ',' << csvField(c.solver) << ',' << csvField(c.preconditionerName) << ','
      << (c.iterative() ? std::to_string(c.holdOrder) : "") << ',' << csvField(c.cutMethod) << ',' << r.subchains
      << ',' << r.rows << ',' << r.evaluations << ',' << r.solves << ',';
    if (ran) {
      f << r.meanIterations() << ',' << r.maxIterations << ',' << r.setupSeconds << ',';
      if (r.timed()) f << r.meanSolveSeconds() << ',' << r.meanEvaluationSeconds();
      else f << ',';
      f << ',';
      if (r.maxResidual >= 0.0) f << r.maxResidual;
      f << ',' << r.maxQddError;
    } else {
      f << ",,,,,,";
    }
    std::string status = statusName(r.status);
    std::transform(status.begin(), status.end(), status.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    f << ',' << status << ',' << csvField(r.message) << '\n';
  }
  f.flush();
  if (!f) throw std::runtime_error(path + ": writing the comparison table failed");
}

void plotCsv(const std::string& csv, const std::string& png)
{
  const std::string script = scriptPath("plot_compare.py");
  std::vector<std::string> args = {CATENA_PYTHON, script, csv, "-o", png};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, CATENA_PYTHON, nullptr, nullptr, argv.data(), environ);
  if (err != 0)
    throw std::runtime_error(std::string("cannot start ") + CATENA_PYTHON + " for " + script + ": " + std::strerror(err) +
                             " (the table is in " + csv + ")");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(script + " failed to plot " + csv + " (the table is written; see its message above)");
}

}  // namespace catena::driver
