#pragma once
/// \file Results_Reader.hpp
/// Read access to a results file written by ResultsWriter (used by the tests
/// and the driver). Opens files of finished runs and of runs that were killed
/// or are still running (via HDF5 SWMR read).
#include <memory>
#include <string>
#include <vector>

namespace catena::results {

class ResultsReader {
public:
  /// One series: rows x width values, row-major.
  struct Series {
    std::vector<double> values;
    long long rows = 0;
    int width = 0;
    double at(long long row, int col = 0) const { return values[row * width + col]; }
  };

  /// Opens read-only. Throws std::runtime_error naming the file if it is
  /// missing or not an HDF5 file.
  explicit ResultsReader(const std::string& path);
  ~ResultsReader();
  ResultsReader(ResultsReader&&) noexcept;
  ResultsReader& operator=(ResultsReader&&) noexcept;
  ResultsReader(const ResultsReader&) = delete;
  ResultsReader& operator=(const ResultsReader&) = delete;

  /// True when the file was still marked open for writing (a killed or a
  /// running SWMR writer) and was opened with SWMR read.
  bool openedWhileMarkedWriting() const;

  /// Value of the root attribute /status ("running", "complete", or a message).
  std::string status() const;
  /// Value of /rows_written: rows that every series holds completely.
  long long rowsWritten() const;

  /// Paths of all series (datasets outside /model), e.g. "energy/kinetic".
  std::vector<std::string> listSeries() const;
  bool exists(const std::string& path) const;  ///< a dataset, group or link at path
  /// Reads a series, limited to rowsWritten() rows. A 1-D dataset has width 1.
  Series readSeries(const std::string& path) const;

  /// Shape of a dataset ({} for a scalar).
  std::vector<unsigned long long> shape(const std::string& path) const;
  /// Whole dataset as doubles / integers (any numeric type), row-major.
  std::vector<double> readDoubles(const std::string& path) const;
  std::vector<long long> readInts(const std::string& path) const;
  /// String dataset (variable or fixed length); readString for a scalar one.
  std::vector<std::string> readStrings(const std::string& path) const;
  std::string readString(const std::string& path) const;

  /// Attributes of the object at objectPath ("/" for the root).
  bool hasAttribute(const std::string& objectPath, const std::string& name) const;
  std::string stringAttribute(const std::string& objectPath, const std::string& name) const;
  long long intAttribute(const std::string& objectPath, const std::string& name) const;
  std::vector<double> doubleAttribute(const std::string& objectPath, const std::string& name) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace catena::results
