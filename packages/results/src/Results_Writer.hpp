#pragma once
/// \file Results_Writer.hpp
/// Time-history output to one HDF5 file, readable with h5py, h5dump, MATLAB.
///
/// File layout (all names relative to the file root):
///   /                       attributes: format, status, rows_written, crash_safety,
///                           flush_interval, created
///   /model                  attributes: nbody, nq, nv, gravity, catena_version, deck_path
///   /model/body_names       (nbody) strings, model (topological) order
///   /model/masses           (nbody) [kg]
///   /model/com              (nbody x 3) mass center in the body frame [m]
///   /model/inertia          (nbody x 3 x 3) central inertia, body-frame axes [kg m^2]
///   /model/joint_names      (nbody) strings; joint k is body k's inboard joint
///   /model/joint_types      (nbody) strings ("Revolute", "Free", ...)
///   /model/parent           (nbody) parent body index, -1 for ground
///   /model/q_adr, q_num, v_adr, v_num   (nbody) per joint, model order
///   /model/deck_order       (njoint) model joint index of each joint as declared in the deck
///   /model/coordinate_names (nq) "joint.q0", "joint.q1", ...
///   /model/speed_names      (nv) "joint.v0", ...
///   /model/deck.xml         scalar string: the input deck text
///   /<series path>          (rows) or (rows x width) float64, extendible, chunked,
///                           fill value NaN; attributes description, units
///
/// Crash safety: the file is built as "<path>.partial" and renamed to `path`
/// at the first row (or flush/close), once it is consistent: a run killed
/// while starting leaves no broken file at `path` (with overwrite, the old
/// file stays until then, and stays for good where a run closes the file
/// before its first row with a status other than "complete": a run that
/// fails at its start replaces nothing). Rows are buffered in memory and written, with the
/// dataset extents, only in flush(); rows_written is updated after the data
/// (two H5Fflush calls), so rows_written never exceeds what every series holds.
/// With Options::swmr (the default) the file uses the HDF5 1.10 format and
/// SWMR write mode, in which HDF5 orders its metadata writes so the file is
/// consistent at every instant: a SIGKILLed run leaves every row up to the
/// last flush. Such a file is still marked "open for writing"; ResultsReader
/// and scripts/plot_results.py open it anyway (SWMR read); for h5dump/h5py
/// run `h5clear -s FILE` once, or use h5py.File(FILE, "r", swmr=True). The
/// same SWMR read lets one watch a run while it is going.
/// With swmr = false the file uses the oldest compatible format (HDF5 1.8
/// readers) and relies on H5Fflush alone; a run killed between flushes leaves
/// a file that opens with any tool, but HDF5 does not order the metadata
/// writes inside one flush, so a kill during a flush can leave a chunk index
/// that points past the end of the file or at stale rows. The driver
/// therefore always writes SWMR files.
#include <memory>
#include <string>
#include <vector>

namespace catena::model {
class Model;
}

namespace catena::results {

/// Storage shape of a series.
enum class Layout {
  ScalarAs1D,  ///< width 1 is stored 1-D (rows); wider series (rows x width)
  Matrix,      ///< always (rows x width), also for width 1 (use for q, v: width nq, nv)
};

class ResultsWriter {
public:
  struct Options {
    std::string path;
    bool overwrite = false;   ///< replace an existing file (else refuse, leaving it untouched)
    int flushInterval = 100;  ///< rows between flushes (each flush makes the rows crash-safe)
    int chunkRows = 256;      ///< rows per HDF5 chunk (capped so a chunk stays <= 1 MiB)
    bool swmr = true;         ///< SWMR write mode (see the file comment)
  };

  /// Creates the file (as "<path>.partial", see above) and writes the model
  /// description (/model). Throws
  /// std::runtime_error if the file exists and !overwrite (the file is not
  /// touched) or if HDF5 fails; the message names the file.
  ResultsWriter(const Options& options, const catena::model::Model& model,
                const std::string& deckText, const std::string& deckPath);
  /// Closes with status "interrupted: ..." unless close() was called. Never throws.
  ~ResultsWriter();
  ResultsWriter(ResultsWriter&&) noexcept;
  ResultsWriter& operator=(ResultsWriter&&) noexcept;
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  /// Defines a series: an extendible float64 dataset at `path` ("time",
  /// "energy/kinetic"; groups are created as needed) with attributes
  /// "description" and "units". Returns a handle for the fast set(). A series
  /// defined after rows were written holds NaN for those rows; with SWMR
  /// that costs a flush and a close/reopen of the file (SWMR write mode
  /// allows no new objects), so define all series before the first row. Throws
  /// std::invalid_argument for a bad or duplicate path, std::logic_error
  /// inside a row.
  int defineSeries(const std::string& path, int width, const std::string& description,
                   const std::string& units, Layout layout = Layout::ScalarAs1D);
  bool hasSeries(const std::string& path) const;
  /// Writes a fixed dataset of strings at `path` (labels of a series' columns,
  /// e.g. "cuts/row_names"), with a "description" attribute. Call it before
  /// the first row, like defineSeries().
  void writeLabels(const std::string& path, const std::vector<std::string>& labels,
                   const std::string& description);
  /// Writes a fixed dataset of integers or doubles at `path` (a table that
  /// does not change with the rows, e.g. "visual/topology"), row-major with
  /// the shape `dims`, and a "description" attribute; groups are created as
  /// needed. Call it before the first row, like defineSeries(). Throws
  /// std::invalid_argument when the values do not fill the shape.
  void writeTable(const std::string& path, const std::vector<int>& values,
                  const std::vector<unsigned long long>& dims, const std::string& description);
  void writeTable(const std::string& path, const std::vector<double>& values,
                  const std::vector<unsigned long long>& dims, const std::string& description);

  int seriesId(const std::string& path) const;  ///< -1 when not defined
  std::vector<std::string> seriesPaths() const;  ///< every series, in the order of their ids
  int seriesWidth(int id) const;

  /// Starts a row: every series is NaN until set.
  void beginRow();
  /// Sets a series' values in the current row (width values). Throws
  /// std::invalid_argument for an unknown series, std::logic_error outside a row.
  void set(int id, const double* values);
  void set(const std::string& path, const double* values);
  void set(const std::string& path, const std::vector<double>& values);  ///< size must equal width
  void set(const std::string& path, double value);                      ///< width-1 series only
  void set(int id, double value);
  /// Appends the row to every series; flushes every flushInterval rows.
  void endRow();

  /// Writes the buffered rows to the file and makes them crash-safe.
  void flush();
  /// Flushes, sets the /status attribute ("complete" or an error message)
  /// and closes the file. Further calls are no-ops.
  void close(const std::string& status = "complete");
  bool isOpen() const;

  long long rowsWritten() const;  ///< rows ended so far (flushed or buffered)
  long long rowsFlushed() const;  ///< rows safe on disk
  const std::string& path() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace catena::results
