#include "Results_Reader.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "Results_Hdf5.hpp"

namespace catena::results {

using detail::check;
using detail::checkStatus;
using detail::Id;
using detail::QuietErrors;

struct ResultsReader::Impl {
  std::string path;
  std::string ctx;
  Id file;
  bool swmrRead = false;

  Id openObject(const std::string& p) const
  {
    const hid_t id = H5Oopen(file, p.c_str(), H5P_DEFAULT);
    if (id < 0) detail::fail(ctx, "no object '" + p + "'");
    return Id(id);
  }

  Id openDataset(const std::string& p) const
  {
    const hid_t id = H5Dopen2(file, p.c_str(), H5P_DEFAULT);
    if (id < 0) detail::fail(ctx, "no dataset '" + p + "'");
    return Id(id);
  }
};

namespace {

herr_t collectDatasets(hid_t group, const char* name, const H5L_info_t* info, void* data)
{
  auto* out = static_cast<std::vector<std::string>*>(data);
  if (info->type != H5L_TYPE_HARD) return 0;
  const std::string n = name;
  if (n == "model" || n.compare(0, 6, "model/") == 0) return 0;
  const hid_t obj = H5Oopen(group, name, H5P_DEFAULT);
  if (obj >= 0) {
    if (H5Iget_type(obj) == H5I_DATASET) out->push_back(n);
    H5Oclose(obj);
  }
  return 0;
}

}  // namespace

namespace {
/// Reads of a metadata block whose checksum fails, in SWMR read mode.
constexpr unsigned kSwmrReadAttempts = 10;
}  // namespace

ResultsReader::ResultsReader(const std::string& path) : impl_(std::make_unique<Impl>())
{
  Impl& d = *impl_;
  d.path = path;
  d.ctx = "results file '" + path + "'";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(d.ctx + " does not exist");
  QuietErrors quiet;
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    detail::hdf5ErrorText();
    throw std::runtime_error(d.ctx + " is not an HDF5 file");
  }
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    // a file still marked as open by a (killed or running) SWMR writer
    const std::string first = detail::hdf5ErrorText();
    Id fapl(H5Pcreate(H5P_FILE_ACCESS));
    H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    // a metadata block whose checksum fails is read again, as a live
    // writer may be rewriting it; HDF5 tries 100 times by default with a
    // sleep that doubles each time, hours for a block a killed writer left
    // torn. kSwmrReadAttempts tries take a moment, then the read fails
    // and says so (docs/reliability.md).
    H5Pset_metadata_read_attempts(fapl, kSwmrReadAttempts);
    f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
    if (f < 0) {
      detail::hdf5ErrorText();
      throw std::runtime_error(d.ctx + ": cannot open (HDF5: " + first +
                               "); if a run was killed, `h5clear -s " + path + "` may help");
    }
    d.swmrRead = true;
  }
  d.file = Id(f);
}

ResultsReader::~ResultsReader() = default;
ResultsReader::ResultsReader(ResultsReader&&) noexcept = default;
ResultsReader& ResultsReader::operator=(ResultsReader&&) noexcept = default;

bool ResultsReader::openedWhileMarkedWriting() const { return impl_->swmrRead; }

std::string ResultsReader::status() const { return stringAttribute("/", "status"); }
long long ResultsReader::rowsWritten() const { return intAttribute("/", "rows_written"); }

std::vector<std::string> ResultsReader::listSeries() const
{
  QuietErrors quiet;
  std::vector<std::string> out;
  checkStatus(H5Lvisit(impl_->file, H5_INDEX_NAME, H5_ITER_INC, collectDatasets, &out), impl_->ctx,
              "H5Lvisit");
  return out;
}

bool ResultsReader::exists(const std::string& path) const
{
  QuietErrors quiet;
  // check each component: H5Lexists fails on a missing intermediate group
  std::string p = path;
  while (!p.empty() && p.front() == '/') p.erase(p.begin());
  if (p.empty()) return true;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = p.find('/', pos);
    const std::string prefix = p.substr(0, end);
    if (H5Lexists(impl_->file, prefix.c_str(), H5P_DEFAULT) <= 0) {
      detail::hdf5ErrorText();
      return false;
    }
    if (end == std::string::npos) return true;
    pos = end + 1;
  }
}

ResultsReader::Series ResultsReader::readSeries(const std::string& path) const
{
  QuietErrors quiet;
  const Impl& d = *impl_;
  Id ds = d.openDataset(path);
  Id fs(check(H5Dget_space(ds), d.ctx, "H5Dget_space"));
  const auto dims = detail::extent(fs);
  if (dims.empty() || dims.size() > 2)
    throw std::runtime_error(d.ctx + ": '" + path + "' is not a series (rank " +
                             std::to_string(dims.size()) + ")");
  Series s;
  s.width = dims.size() == 1 ? 1 : static_cast<int>(dims[1]);
  long long rows = static_cast<long long>(dims[0]);
  if (H5Aexists(d.file, "rows_written") > 0)
    rows = std::min(rows, detail::readIntAttribute(d.file, "rows_written", d.ctx));
  s.rows = std::max(rows, 0LL);
  s.values.assign(static_cast<std::size_t>(s.rows) * s.width, 0.0);
  if (s.values.empty()) return s;
  const hsize_t st[2] = {0, 0}, cn[2] = {static_cast<hsize_t>(s.rows), static_cast<hsize_t>(s.width)};
  checkStatus(H5Sselect_hyperslab(fs, H5S_SELECT_SET, st, nullptr, cn, nullptr), d.ctx, "select");
  Id ms(check(H5Screate_simple(static_cast<int>(dims.size()), cn, nullptr), d.ctx, "H5Screate"));
  checkStatus(H5Dread(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, s.values.data()), d.ctx,
              "read series '" + path + "'");
  return s;
}

std::vector<unsigned long long> ResultsReader::shape(const std::string& path) const
{
  QuietErrors quiet;
  Id ds = impl_->openDataset(path);
  Id fs(check(H5Dget_space(ds), impl_->ctx, "H5Dget_space"));
  const auto dims = detail::extent(fs);
  return {dims.begin(), dims.end()};
}

std::vector<double> ResultsReader::readDoubles(const std::string& path) const
{
  QuietErrors quiet;
  Id ds = impl_->openDataset(path);
  Id fs(check(H5Dget_space(ds), impl_->ctx, "H5Dget_space"));
  std::vector<double> v(static_cast<std::size_t>(std::max<hssize_t>(H5Sget_simple_extent_npoints(fs), 0)));
  if (!v.empty())
    checkStatus(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), impl_->ctx,
                "read '" + path + "'");
  return v;
}

std::vector<long long> ResultsReader::readInts(const std::string& path) const
{
  QuietErrors quiet;
  Id ds = impl_->openDataset(path);
  Id fs(check(H5Dget_space(ds), impl_->ctx, "H5Dget_space"));
  std::vector<long long> v(
      static_cast<std::size_t>(std::max<hssize_t>(H5Sget_simple_extent_npoints(fs), 0)));
  if (!v.empty())
    checkStatus(H5Dread(ds, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), impl_->ctx,
                "read '" + path + "'");
  return v;
}

std::vector<std::string> ResultsReader::readStrings(const std::string& path) const
{
  QuietErrors quiet;
  Id ds = impl_->openDataset(path);
  return detail::readStringDataset(ds, impl_->ctx + ", dataset '" + path + "'");
}

std::string ResultsReader::readString(const std::string& path) const
{
  const auto v = readStrings(path);
  return v.empty() ? std::string() : v.front();
}

bool ResultsReader::hasAttribute(const std::string& objectPath, const std::string& name) const
{
  QuietErrors quiet;
  if (!exists(objectPath)) return false;
  Id obj = impl_->openObject(objectPath);
  const htri_t r = H5Aexists(obj, name.c_str());
  if (r < 0) detail::hdf5ErrorText();
  return r > 0;
}

std::string ResultsReader::stringAttribute(const std::string& objectPath, const std::string& name) const
{
  QuietErrors quiet;
  Id obj = impl_->openObject(objectPath);
  return detail::readStringAttribute(obj, name, impl_->ctx + ", object '" + objectPath + "'");
}

long long ResultsReader::intAttribute(const std::string& objectPath, const std::string& name) const
{
  QuietErrors quiet;
  Id obj = impl_->openObject(objectPath);
  return detail::readIntAttribute(obj, name, impl_->ctx + ", object '" + objectPath + "'");
}

std::vector<double> ResultsReader::doubleAttribute(const std::string& objectPath,
                                                   const std::string& name) const
{
  QuietErrors quiet;
  Id obj = impl_->openObject(objectPath);
  return detail::readDoubleAttribute(obj, name, impl_->ctx + ", object '" + objectPath + "'");
}

}  // namespace catena::results
