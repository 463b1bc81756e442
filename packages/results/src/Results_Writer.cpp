#include "Results_Writer.hpp"

#include <algorithm>
#include <ctime>
#include <exception>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "Model_Model.hpp"
#include "Results_Hdf5.hpp"

#include <catena/version.hpp>

namespace catena::results {

using detail::check;
using detail::checkStatus;
using detail::Id;
using detail::QuietErrors;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr hsize_t kMaxChunkBytes = 1u << 20;  // 1 MiB

std::string nowIso8601()
{
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", &tm);
  return buf;
}

/// "a/b/c" from "/a/b/c"; throws std::invalid_argument for a malformed path.
std::string normalizeSeriesPath(const std::string& in)
{
  std::string p = in;
  while (!p.empty() && p.front() == '/') p.erase(p.begin());
  const std::string who = "results series '" + in + "': ";
  if (p.empty()) throw std::invalid_argument(who + "the path is empty");
  if (p.back() == '/') throw std::invalid_argument(who + "the path ends with '/'");
  std::size_t start = 0;
  bool first = true;
  while (start <= p.size()) {
    const std::size_t end = std::min(p.find('/', start), p.size());
    const std::string part = p.substr(start, end - start);
    if (part.empty() || part == "." || part == "..")
      throw std::invalid_argument(who + "empty, '.' or '..' path component");
    if (first && part == "model")
      throw std::invalid_argument(who + "'/model' is reserved for the model description");
    first = false;
    start = end + 1;
  }
  return p;
}

/// "conservative" when the total energy (kinetic, gravity, springs,
/// tensions) of the model is constant, else what changes it
std::string energyBalance(const model::Model& m)
{
  std::vector<std::string> why;
  auto add = [&](const std::string& w) {
    if (why.size() < 4) why.push_back(w);
    else if (why.size() == 4) why.push_back("...");
  };
  for (int k = 0; k < m.nbody(); ++k) {
    const model::JointLoad& l = m.jointLoads()[k];
    if (l.damping != 0.0) add("damping in joint '" + m.joint(k).name + "'");
    if (!l.constant.empty() || !l.table.empty()) add("applied force in joint '" + m.joint(k).name + "'");
    if (m.isPrescribed(k)) add("specified motion of joint '" + m.joint(k).name + "'");
  }
  if (!m.bodyLoads().empty()) add("body loads");
  for (const model::PointToPointElement& e : m.pointToPoint())
    if (e.damping != 0.0) add("damping in element '" + e.name + "'");
  if (why.empty()) return "conservative";
  std::string s = "not conservative:";
  for (std::size_t i = 0; i < why.size(); ++i) s += (i ? ", " : " ") + why[i];
  return s;
}

}  // namespace

struct ResultsWriter::Impl {
  struct Series {
    std::string path;
    int width = 0;
    bool oneD = false;
    Id dset;
    std::vector<double> buffer;  // rows not yet in the file (plus the open row), row-major
  };

  Options opt;
  std::string ctx;  // "results file 'path'"
  Id fapl;
  Id file;
  std::vector<Series> series;
  std::unordered_map<std::string, int> index;
  long long rowsOnDisk = 0;
  long long pending = 0;  // completed rows in the buffers
  bool inRow = false;
  bool swmrActive = false;
  bool published = false;  // the file has its final name (see publish())
  bool replaces = false;   // an existing file at the path is to be replaced (overwrite)
  bool closed = false;
  std::string openPath;    // where the file is now: "<path>.partial", then path

  static std::string partialPath(const std::string& p) { return p + ".partial"; }

  hsize_t chunkRowsFor(int width) const
  {
    const hsize_t rowBytes = sizeof(double) * static_cast<hsize_t>(std::max(width, 1));
    const hsize_t cap = std::max<hsize_t>(1, kMaxChunkBytes / rowBytes);
    return std::min<hsize_t>(static_cast<hsize_t>(opt.chunkRows), cap);
  }

  Id datasetAccess(int width) const
  {
    Id dapl(check(H5Pcreate(H5P_DATASET_ACCESS), ctx, "H5Pcreate"));
    const std::size_t chunkBytes = chunkRowsFor(width) * sizeof(double) * std::max(width, 1);
    // room for the partly filled last chunk and the next one; w0 = 1: evict
    // fully written chunks first
    H5Pset_chunk_cache(dapl, 521, std::max<std::size_t>(2 * kMaxChunkBytes, 2 * chunkBytes), 1.0);
    return dapl;
  }

  void openDataset(Series& s)
  {
    Id dapl = datasetAccess(s.width);
    s.dset = Id(check(H5Dopen2(file, s.path.c_str(), dapl), ctx, "reopen series '" + s.path + "'"));
  }

  void createDataset(Series& s, const std::string& description, const std::string& units)
  {
    const hsize_t w = static_cast<hsize_t>(s.width);
    const hsize_t rows = static_cast<hsize_t>(rowsOnDisk);
    Id space;
    Id dcpl(check(H5Pcreate(H5P_DATASET_CREATE), ctx, "H5Pcreate"));
    if (s.oneD) {
      const hsize_t dims[1] = {rows}, maxd[1] = {H5S_UNLIMITED}, chunk[1] = {chunkRowsFor(1)};
      space = Id(check(H5Screate_simple(1, dims, maxd), ctx, "H5Screate_simple"));
      checkStatus(H5Pset_chunk(dcpl, 1, chunk), ctx, "H5Pset_chunk");
    } else {
      const hsize_t dims[2] = {rows, w};
      const hsize_t maxd[2] = {H5S_UNLIMITED, w > 0 ? w : H5S_UNLIMITED};
      const hsize_t chunk[2] = {chunkRowsFor(s.width), std::max<hsize_t>(w, 1)};
      space = Id(check(H5Screate_simple(2, dims, maxd), ctx, "H5Screate_simple"));
      checkStatus(H5Pset_chunk(dcpl, 2, chunk), ctx, "H5Pset_chunk");
    }
    const double fill = kNaN;
    checkStatus(H5Pset_fill_value(dcpl, H5T_NATIVE_DOUBLE, &fill), ctx, "H5Pset_fill_value");
    Id lcpl(check(H5Pcreate(H5P_LINK_CREATE), ctx, "H5Pcreate"));
    checkStatus(H5Pset_create_intermediate_group(lcpl, 1), ctx, "H5Pset_create_intermediate_group");
    Id dapl = datasetAccess(s.width);
    s.dset = Id(check(H5Dcreate2(file, s.path.c_str(), H5T_IEEE_F64LE, space, lcpl, dcpl, dapl), ctx,
                      "create series '" + s.path + "'"));
    detail::writeStringAttribute(s.dset, "description", description, ctx);
    detail::writeStringAttribute(s.dset, "units", units, ctx);
  }

  void startSwmr()
  {
    if (!opt.swmr || swmrActive) return;
    checkStatus(H5Fflush(file, H5F_SCOPE_GLOBAL), ctx, "H5Fflush");
    checkStatus(H5Fstart_swmr_write(file), ctx, "H5Fstart_swmr_write");
    swmrActive = true;
  }

  /// SWMR write mode allows no new objects: close and reopen the file normally.
  void leaveSwmr()
  {
    if (!swmrActive) return;
    for (auto& s : series) s.dset.reset();
    const hid_t f = file.release();
    checkStatus(H5Fclose(f), ctx, "H5Fclose");
    swmrActive = false;
    file = Id(check(H5Fopen(openPath.c_str(), H5F_ACC_RDWR, fapl), ctx, "reopen"));
    for (auto& s : series) openDataset(s);
  }

  /// The file is built under "<path>.partial" and gets its final name only
  /// once it is consistent on disk (and, with SWMR, in SWMR write mode): a run
  /// killed while the model and the series are being written leaves no file
  /// at `path` (an existing one, with overwrite, stays as it was).
  void publish()
  {
    if (published) return;
    checkStatus(H5Fflush(file, H5F_SCOPE_GLOBAL), ctx, "H5Fflush");
    if (opt.swmr) startSwmr();
    const std::string from = openPath;
    if (!opt.overwrite) {
      // link() refuses to replace a file that appeared since the constructor
      if (::link(from.c_str(), opt.path.c_str()) == 0) {
        ::unlink(from.c_str());
      } else if (errno == EEXIST) {
        throw std::runtime_error(ctx + " appeared while the run was starting; it was left "
                                 "untouched and the results are in '" + from + "'");
      } else if (std::rename(from.c_str(), opt.path.c_str()) != 0) {
        throw std::runtime_error(ctx + ": cannot rename '" + from + "' to it: " + std::strerror(errno));
      }
    } else if (std::rename(from.c_str(), opt.path.c_str()) != 0) {
      throw std::runtime_error(ctx + ": cannot rename '" + from + "' to it: " + std::strerror(errno));
    }
    openPath = opt.path;
    published = true;
  }

  void writeRowsWritten(long long n)
  {
    detail::writeIntAttribute(file, "rows_written", n, ctx);
  }

  void flush()
  {
    if (!file.valid()) return;
    publish();
    if (opt.swmr && !swmrActive) startSwmr();
    if (pending > 0) {
      const hsize_t start = static_cast<hsize_t>(rowsOnDisk);
      const hsize_t count = static_cast<hsize_t>(pending);
      for (auto& s : series) {
        const hsize_t w = static_cast<hsize_t>(s.width);
        const std::string what = "append to series '" + s.path + "'";
        if (s.oneD) {
          const hsize_t dims[1] = {start + count};
          checkStatus(H5Dset_extent(s.dset, dims), ctx, what);
        } else {
          const hsize_t dims[2] = {start + count, w};
          checkStatus(H5Dset_extent(s.dset, dims), ctx, what);
        }
        if (w == 0) continue;
        Id fs(check(H5Dget_space(s.dset), ctx, what));
        const hsize_t st[2] = {start, 0}, cn[2] = {count, w};
        checkStatus(H5Sselect_hyperslab(fs, H5S_SELECT_SET, st, nullptr, cn, nullptr), ctx, what);
        Id ms(check(H5Screate_simple(s.oneD ? 1 : 2, cn, nullptr), ctx, what));
        checkStatus(H5Dwrite(s.dset, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, s.buffer.data()), ctx,
                    what);
      }
    }
    // first the rows and the extents, then the row count: rows_written never
    // exceeds what every series holds, even if the process dies inside a flush
    checkStatus(H5Fflush(file, H5F_SCOPE_GLOBAL), ctx, "H5Fflush");
    for (auto& s : series) s.buffer.erase(s.buffer.begin(), s.buffer.begin() + pending * s.width);
    rowsOnDisk += pending;
    pending = 0;
    writeRowsWritten(rowsOnDisk);
    checkStatus(H5Fflush(file, H5F_SCOPE_GLOBAL), ctx, "H5Fflush");
  }

  void close(const std::string& status)
  {
    if (closed) return;
    if (!published && replaces && pending == 0 && rowsOnDisk == 0 && status != "complete") {
      // a run that fails before its first row replaces nothing: the old
      // file stays, and the unfinished one goes
      for (auto& s : series) s.dset.reset();
      file.reset();
      closed = true;
      ::unlink(openPath.c_str());
      return;
    }
    try {
      if (inRow) {  // an unfinished row is dropped
        for (auto& s : series) s.buffer.resize(s.buffer.size() - s.width);
        inRow = false;
      }
      flush();
      for (auto& s : series) s.dset.reset();
      if (swmrActive) {  // attributes may not be rewritten in SWMR mode
        const hid_t f = file.release();
        checkStatus(H5Fclose(f), ctx, "H5Fclose");
        swmrActive = false;
        file = Id(check(H5Fopen(openPath.c_str(), H5F_ACC_RDWR, fapl), ctx, "reopen"));
      }
      detail::writeStringAttribute(file, "status", status, ctx);
      writeRowsWritten(rowsOnDisk);
      const hid_t f = file.release();
      closed = true;
      checkStatus(H5Fclose(f), ctx, "H5Fclose");
    } catch (...) {
      for (auto& s : series) s.dset.reset();
      file.reset();
      closed = true;
      throw;
    }
  }

  void writeModel(const model::Model& m, const std::string& deckText, const std::string& deckPath)
  {
    Id g(check(H5Gcreate2(file, "model", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), ctx,
               "create group /model"));
    const int nb = m.nbody();
    const hsize_t n = static_cast<hsize_t>(nb);
    detail::writeIntAttribute(g, "nbody", nb, ctx);
    detail::writeIntAttribute(g, "nq", m.nq(), ctx);
    detail::writeIntAttribute(g, "nv", m.nv(), ctx);
    detail::writeDoubleAttribute(g, "gravity", {m.gravity()[0], m.gravity()[1], m.gravity()[2]}, ctx);
    detail::writeStringAttribute(g, "catena_version", CATENA_VERSION_STRING, ctx);
    detail::writeStringAttribute(g, "deck_path", deckPath, ctx);
    detail::writeStringAttribute(g, "energy_balance", energyBalance(m), ctx);
    detail::writeStringAttribute(
        g, "description",
        "Model as simulated: bodies and joints in topological (model) order, body k's inboard "
        "joint is joint k; deck_order maps deck joint order to model order",
        ctx);

    std::vector<std::string> bodyNames(nb), jointNames(nb), jointTypes(nb);
    std::vector<double> mass(nb), com(3 * nb), inertia(9 * nb);
    std::vector<int> parent(nb), qAdr(nb), qNum(nb), vAdr(nb), vNum(nb);
    std::vector<std::string> qNames(m.nq()), vNames(m.nv());
    for (int k = 0; k < nb; ++k) {
      const model::Body& b = m.body(k);
      const model::Joint& j = m.joint(k);
      bodyNames[k] = b.name;
      jointNames[k] = j.name;
      jointTypes[k] = model::jointTypeName(j.type);
      mass[k] = b.mass;
      for (int r = 0; r < 3; ++r) {
        com[3 * k + r] = b.com[r];
        for (int c = 0; c < 3; ++c) inertia[9 * k + 3 * r + c] = b.inertia(r, c);
      }
      parent[k] = m.parent(k);
      qAdr[k] = m.qAdr(k);
      qNum[k] = m.qNum(k);
      vAdr[k] = m.vAdr(k);
      vNum[k] = m.vNum(k);
      for (int i = 0; i < m.qNum(k); ++i) qNames[m.qAdr(k) + i] = j.name + ".q" + std::to_string(i);
      for (int i = 0; i < m.vNum(k); ++i) vNames[m.vAdr(k) + i] = j.name + ".v" + std::to_string(i);
    }
    const std::vector<int>& deckOrder = m.deckOrder();

    auto annotate = [&](const char* name, const std::string& description, const std::string& units) {
      Id d(check(H5Dopen2(g, name, H5P_DEFAULT), ctx, std::string("open /model/") + name));
      detail::writeStringAttribute(d, "description", description, ctx);
      if (!units.empty()) detail::writeStringAttribute(d, "units", units, ctx);
    };
    detail::writeStrings(g, "body_names", bodyNames, ctx);
    detail::writeDoubles(g, "masses", mass, {n}, ctx);
    annotate("masses", "body mass", "kg");
    detail::writeDoubles(g, "com", com, {n, 3}, ctx);
    annotate("com", "mass center in the body frame", "m");
    detail::writeDoubles(g, "inertia", inertia, {n, 3, 3}, ctx);
    annotate("inertia", "central inertia tensor, body-frame axes", "kg m^2");
    detail::writeStrings(g, "joint_names", jointNames, ctx);
    annotate("joint_names", "joint k connects parent[k] to body k", "");
    detail::writeStrings(g, "joint_types", jointTypes, ctx);
    detail::writeInts(g, "parent", parent, {n}, ctx);
    annotate("parent", "parent body index of body k, -1 for ground", "");
    detail::writeInts(g, "q_adr", qAdr, {n}, ctx);
    annotate("q_adr", "first coordinate of joint k in q", "");
    detail::writeInts(g, "q_num", qNum, {n}, ctx);
    detail::writeInts(g, "v_adr", vAdr, {n}, ctx);
    annotate("v_adr", "first generalized speed of joint k in v", "");
    detail::writeInts(g, "v_num", vNum, {n}, ctx);
    detail::writeInts(g, "deck_order", deckOrder, {static_cast<hsize_t>(deckOrder.size())}, ctx);
    annotate("deck_order", "model joint index of the i-th joint declared in the deck", "");
    detail::writeStrings(g, "coordinate_names", qNames, ctx);
    annotate("coordinate_names", "names of the columns of q", "");
    detail::writeStrings(g, "speed_names", vNames, ctx);
    annotate("speed_names", "names of the columns of v and qdd", "");
    detail::writeString(g, "deck.xml", deckText, ctx);
    annotate("deck.xml", "the input deck text", "");
  }

  template <class T>
  void writeTable(const std::string& path, const std::vector<T>& values,
                  const std::vector<unsigned long long>& dims, const std::string& description)
  {
    if (closed) throw std::logic_error(ctx + ": writeTable() after close()");
    const std::string p = normalizeSeriesPath(path);
    unsigned long long n = 1;
    for (unsigned long long k : dims) n *= k;
    if (n != values.size())
      throw std::invalid_argument("results table '" + p + "': " + std::to_string(values.size()) +
                                  " values for a shape of " + std::to_string(n));
    QuietErrors quiet;
    if (swmrActive) {
      flush();
      leaveSwmr();
    }
    // the groups on the way, as defineSeries() makes them
    std::size_t slash = p.find('/');
    while (slash != std::string::npos) {
      const std::string g = p.substr(0, slash);
      if (H5Lexists(file, g.c_str(), H5P_DEFAULT) <= 0)
        Id group(check(H5Gcreate2(file, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), ctx, "create group '" + g + "'"));
      slash = p.find('/', slash + 1);
    }
    const std::vector<hsize_t> shape(dims.begin(), dims.end());
    if constexpr (std::is_same_v<T, int>)
      detail::writeInts(file, p, values, shape, ctx);
    else
      detail::writeDoubles(file, p, values, shape, ctx);
    Id dset(check(H5Dopen2(file, p.c_str(), H5P_DEFAULT), ctx, "open '" + p + "'"));
    detail::writeStringAttribute(dset, "description", description, ctx);
  }

  Series& at(int id, const char* fn)
  {
    if (id < 0 || id >= static_cast<int>(series.size()))
      throw std::invalid_argument(std::string("ResultsWriter::") + fn + ": no series with id " +
                                  std::to_string(id));
    return series[id];
  }

  Series& inRowAt(int id, const char* fn)
  {
    if (closed) throw std::logic_error(ctx + ": " + fn + "() after close()");
    if (!inRow) throw std::logic_error(ctx + ": " + fn + "() outside beginRow()/endRow()");
    return at(id, fn);
  }

  int idOf(const std::string& path, const char* fn) const
  {
    std::string p = path;
    while (!p.empty() && p.front() == '/') p.erase(p.begin());
    const auto it = index.find(p);
    if (it == index.end())
      throw std::invalid_argument(std::string("ResultsWriter::") + fn + ": series '" + path +
                                  "' is not defined (defineSeries first)");
    return it->second;
  }
};

ResultsWriter::ResultsWriter(const Options& options, const model::Model& model,
                             const std::string& deckText, const std::string& deckPath)
    : impl_(std::make_unique<Impl>())
{
  Impl& d = *impl_;
  d.opt = options;
  d.ctx = "results file '" + options.path + "'";
  if (options.path.empty()) throw std::invalid_argument("results file: the path is empty");
  if (options.flushInterval < 1)
    throw std::invalid_argument(d.ctx + ": flushInterval must be at least 1");
  if (options.chunkRows < 1) throw std::invalid_argument(d.ctx + ": chunkRows must be at least 1");

  std::error_code ec;
  const auto st = std::filesystem::symlink_status(options.path, ec);
  const bool exists = !ec && std::filesystem::exists(st);
  if (exists && !options.overwrite)
    throw std::runtime_error(d.ctx +
                             " already exists; it was left untouched. Pass the overwrite option "
                             "(deck parameter 'Overwrite' or command line --overwrite) to replace "
                             "it, or choose another results file");
  if (exists && std::filesystem::is_directory(st))
    throw std::runtime_error(d.ctx + " is a directory");
  // files are sacred: the results never go over the deck they come from
  if (exists && !deckPath.empty() && std::filesystem::equivalent(options.path, deckPath, ec))
    throw std::runtime_error(d.ctx + " is the deck '" + deckPath + "' itself; it was left untouched. "
                             "Choose another results file");
  d.replaces = exists;

  QuietErrors quiet;
  d.fapl = Id(check(H5Pcreate(H5P_FILE_ACCESS), d.ctx, "H5Pcreate"));
  if (options.swmr)
    checkStatus(H5Pset_libver_bounds(d.fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), d.ctx,
                "H5Pset_libver_bounds");
  // A leftover "<path>.partial" is from a run killed while starting. Unlink
  // it rather than truncate it: killed inside publish() it may still be a
  // second name of the published file.
  d.openPath = Impl::partialPath(options.path);
  if (::unlink(d.openPath.c_str()) != 0 && errno != ENOENT)
    throw std::runtime_error(d.ctx + ": cannot remove the leftover '" + d.openPath +
                             "': " + std::strerror(errno));
  const hid_t f = H5Fcreate(d.openPath.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, d.fapl);
  if (f < 0) detail::fail(d.ctx, "cannot create '" + d.openPath + "'");
  d.file = Id(f);
  try {
    detail::writeStringAttribute(d.file, "format", "catena-results", d.ctx);
    detail::writeIntAttribute(d.file, "format_version", 1, d.ctx);
    detail::writeStringAttribute(d.file, "status", "running", d.ctx);
    detail::writeIntAttribute(d.file, "rows_written", 0, d.ctx);
    detail::writeStringAttribute(d.file, "crash_safety", options.swmr ? "swmr" : "flush", d.ctx);
    detail::writeIntAttribute(d.file, "flush_interval", options.flushInterval, d.ctx);
    detail::writeStringAttribute(d.file, "created", nowIso8601(), d.ctx);
    d.writeModel(model, deckText, deckPath);
    checkStatus(H5Fflush(d.file, H5F_SCOPE_GLOBAL), d.ctx, "H5Fflush");
  } catch (...) {
    d.file.reset();
    d.closed = true;
    ::unlink(d.openPath.c_str());
    throw;
  }
}

ResultsWriter::~ResultsWriter()
{
  if (!impl_ || impl_->closed) return;
  try {
    QuietErrors quiet;
    impl_->close(std::uncaught_exceptions() > 0
                     ? "interrupted: an exception unwound past the results writer"
                     : "interrupted: the results writer was destroyed without close()");
  } catch (...) {
  }
}

ResultsWriter::ResultsWriter(ResultsWriter&&) noexcept = default;
ResultsWriter& ResultsWriter::operator=(ResultsWriter&& o) noexcept
{
  if (this != &o) {
    if (impl_ && !impl_->closed) {
      try {
        impl_->close("interrupted: the results writer was replaced without close()");
      } catch (...) {
      }
    }
    impl_ = std::move(o.impl_);
  }
  return *this;
}

int ResultsWriter::defineSeries(const std::string& path, int width, const std::string& description,
                                const std::string& units, Layout layout)
{
  Impl& d = *impl_;
  if (d.closed) throw std::logic_error(d.ctx + ": defineSeries() after close()");
  if (d.inRow) throw std::logic_error(d.ctx + ": defineSeries() inside a row");
  const std::string p = normalizeSeriesPath(path);
  if (width < 0) throw std::invalid_argument("results series '" + p + "': negative width");
  if (d.index.count(p)) throw std::invalid_argument("results series '" + p + "' is defined twice");
  for (const auto& s : d.series) {
    if (s.path.compare(0, p.size() + 1, p + "/") == 0 || p.compare(0, s.path.size() + 1, s.path + "/") == 0)
      throw std::invalid_argument("results series '" + p + "' clashes with series '" + s.path +
                                  "' (one would be a group holding the other)");
  }
  QuietErrors quiet;
  if (d.swmrActive) {
    d.flush();
    d.leaveSwmr();
  }
  Impl::Series s;
  s.path = p;
  s.width = width;
  s.oneD = width == 1 && layout == Layout::ScalarAs1D;
  s.buffer.assign(static_cast<std::size_t>(d.pending) * width, kNaN);
  d.createDataset(s, description, units);
  d.series.push_back(std::move(s));
  const int id = static_cast<int>(d.series.size()) - 1;
  d.index.emplace(p, id);
  return id;
}

void ResultsWriter::writeLabels(const std::string& path, const std::vector<std::string>& labels,
                                const std::string& description)
{
  Impl& d = *impl_;
  if (d.closed) throw std::logic_error(d.ctx + ": writeLabels() after close()");
  const std::string p = normalizeSeriesPath(path);
  QuietErrors quiet;
  if (d.swmrActive) {
    d.flush();
    d.leaveSwmr();
  }
  detail::writeStrings(d.file, p, labels, d.ctx);
  Id dset(check(H5Dopen2(d.file, p.c_str(), H5P_DEFAULT), d.ctx, "open '" + p + "'"));
  detail::writeStringAttribute(dset, "description", description, d.ctx);
}

void ResultsWriter::writeTable(const std::string& path, const std::vector<int>& values,
                               const std::vector<unsigned long long>& dims, const std::string& description)
{
  impl_->writeTable(path, values, dims, description);
}

void ResultsWriter::writeTable(const std::string& path, const std::vector<double>& values,
                               const std::vector<unsigned long long>& dims, const std::string& description)
{
  impl_->writeTable(path, values, dims, description);
}

bool ResultsWriter::hasSeries(const std::string& path) const { return seriesId(path) >= 0; }

int ResultsWriter::seriesId(const std::string& path) const
{
  std::string p = path;
  while (!p.empty() && p.front() == '/') p.erase(p.begin());
  const auto it = impl_->index.find(p);
  return it == impl_->index.end() ? -1 : it->second;
}

std::vector<std::string> ResultsWriter::seriesPaths() const
{
  std::vector<std::string> out;
  for (const auto& s : impl_->series) out.push_back(s.path);
  return out;
}

int ResultsWriter::seriesWidth(int id) const { return impl_->at(id, "seriesWidth").width; }

void ResultsWriter::beginRow()
{
  Impl& d = *impl_;
  if (d.closed) throw std::logic_error(d.ctx + ": beginRow() after close()");
  if (d.inRow) throw std::logic_error(d.ctx + ": beginRow() twice without endRow()");
  if (!d.published || (d.opt.swmr && !d.swmrActive)) {
    QuietErrors quiet;
    d.publish();
    d.startSwmr();
  }
  for (auto& s : d.series) s.buffer.insert(s.buffer.end(), s.width, kNaN);
  d.inRow = true;
}

void ResultsWriter::set(int id, const double* values)
{
  Impl::Series& s = impl_->inRowAt(id, "set");
  std::copy(values, values + s.width, s.buffer.end() - s.width);
}

void ResultsWriter::set(int id, double value)
{
  Impl::Series& s = impl_->inRowAt(id, "set");
  if (s.width != 1)
    throw std::invalid_argument("results series '" + s.path + "' has width " +
                                std::to_string(s.width) + ", not 1");
  s.buffer.back() = value;
}

void ResultsWriter::set(const std::string& path, const double* values)
{
  set(impl_->idOf(path, "set"), values);
}

void ResultsWriter::set(const std::string& path, const std::vector<double>& values)
{
  const int id = impl_->idOf(path, "set");
  const Impl::Series& s = impl_->at(id, "set");
  if (static_cast<int>(values.size()) != s.width)
    throw std::invalid_argument("results series '" + s.path + "' has width " +
                                std::to_string(s.width) + ", got " + std::to_string(values.size()) +
                                " values");
  set(id, values.data());
}

void ResultsWriter::set(const std::string& path, double value) { set(impl_->idOf(path, "set"), value); }

void ResultsWriter::endRow()
{
  Impl& d = *impl_;
  if (d.closed) throw std::logic_error(d.ctx + ": endRow() after close()");
  if (!d.inRow) throw std::logic_error(d.ctx + ": endRow() without beginRow()");
  d.inRow = false;
  ++d.pending;
  if (d.pending >= d.opt.flushInterval) {
    QuietErrors quiet;
    d.flush();
  }
}

void ResultsWriter::flush()
{
  Impl& d = *impl_;
  if (d.closed) return;
  QuietErrors quiet;
  if (!d.inRow) {
    d.flush();
    return;
  }
  // keep the open row in the buffers, write the completed ones
  std::vector<std::vector<double>> open(d.series.size());
  for (std::size_t i = 0; i < d.series.size(); ++i) {
    auto& b = d.series[i].buffer;
    open[i].assign(b.end() - d.series[i].width, b.end());
    b.resize(b.size() - d.series[i].width);
  }
  d.flush();
  for (std::size_t i = 0; i < d.series.size(); ++i)
    d.series[i].buffer.insert(d.series[i].buffer.end(), open[i].begin(), open[i].end());
}

void ResultsWriter::close(const std::string& status)
{
  QuietErrors quiet;
  impl_->close(status);
}

bool ResultsWriter::isOpen() const { return impl_ && !impl_->closed; }
long long ResultsWriter::rowsWritten() const { return impl_->rowsOnDisk + impl_->pending; }
long long ResultsWriter::rowsFlushed() const { return impl_->rowsOnDisk; }
const std::string& ResultsWriter::path() const { return impl_->opt.path; }

}  // namespace catena::results
