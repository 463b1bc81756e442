#include "Results_Hdf5.hpp"

#include <cstring>
#include <stdexcept>

namespace catena::results::detail {

namespace {

herr_t collect(unsigned n, const H5E_error2_t* err, void* data)
{
  auto* out = static_cast<std::vector<std::string>*>(data);
  if (err && err->desc && *err->desc) {
    std::string s = err->desc;
    if (err->func_name) s += std::string(" [") + err->func_name + "]";
    out->push_back(s);
  }
  (void)n;
  return 0;
}

/// Reads a string of either storage kind (variable or fixed length) from an
/// attribute or dataset: `read` is H5Aread or H5Dread-like.
template <class ReadFn>
std::vector<std::string> readStrings(hid_t fileType, hid_t space, ReadFn read,
                                     const std::string& context, const std::string& what)
{
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) fail(context, "cannot size " + what);
  std::vector<std::string> out(static_cast<std::size_t>(n));
  if (n == 0) return out;
  if (H5Tget_class(fileType) != H5T_STRING) fail(context, what + " is not a string");
  if (H5Tis_variable_str(fileType) > 0) {
    Id mt(check(H5Tcopy(H5T_C_S1), context, "H5Tcopy"));
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5Tget_cset(fileType));
    std::vector<char*> buf(out.size(), nullptr);
    if (read(mt.get(), buf.data()) < 0) fail(context, "cannot read " + what);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = buf[i] ? buf[i] : "";
    H5Dvlen_reclaim(mt, space, H5P_DEFAULT, buf.data());
  } else {
    const std::size_t len = H5Tget_size(fileType);
    Id mt(check(H5Tcopy(H5T_C_S1), context, "H5Tcopy"));
    H5Tset_size(mt, len);
    H5Tset_strpad(mt, H5T_STR_NULLPAD);
    std::vector<char> buf(len * out.size() + 1, '\0');
    if (read(mt.get(), buf.data()) < 0) fail(context, "cannot read " + what);
    for (std::size_t i = 0; i < out.size(); ++i) {
      const char* s = buf.data() + i * len;
      out[i] = std::string(s, strnlen(s, len));
    }
  }
  return out;
}

Id scalarOrSimple(const std::vector<hsize_t>& dims, const std::string& context)
{
  if (dims.empty()) return Id(check(H5Screate(H5S_SCALAR), context, "H5Screate"));
  return Id(check(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), context,
                  "H5Screate_simple"));
}

}  // namespace

std::string hdf5ErrorText()
{
  std::vector<std::string> msgs;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect, &msgs);
  H5Eclear2(H5E_DEFAULT);
  std::string s;
  // the outermost (API) message first, then the innermost cause
  if (!msgs.empty()) s = msgs.front();
  if (msgs.size() > 1) s += "; cause: " + msgs.back();
  return s;
}

QuietErrors::QuietErrors()
{
  H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

void fail(const std::string& context, const std::string& what)
{
  const std::string h5 = hdf5ErrorText();
  throw std::runtime_error(context + ": " + what + (h5.empty() ? "" : " (HDF5: " + h5 + ")"));
}

hid_t check(hid_t id, const std::string& context, const std::string& what)
{
  if (id < 0) fail(context, what + " failed");
  return id;
}

void checkStatus(herr_t status, const std::string& context, const std::string& what)
{
  if (status < 0) fail(context, what + " failed");
}

Id stringType()
{
  Id t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

void writeStringAttribute(hid_t obj, const std::string& name, const std::string& value,
                          const std::string& context)
{
  const std::string what = "attribute '" + name + "'";
  if (H5Aexists(obj, name.c_str()) > 0) checkStatus(H5Adelete(obj, name.c_str()), context, "delete " + what);
  Id t = stringType();
  Id sp = scalarOrSimple({}, context);
  Id a(check(H5Acreate2(obj, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT), context, "create " + what));
  const char* p = value.c_str();
  checkStatus(H5Awrite(a, t, &p), context, "write " + what);
}

void writeIntAttribute(hid_t obj, const std::string& name, long long value,
                       const std::string& context)
{
  const std::string what = "attribute '" + name + "'";
  Id a;
  if (H5Aexists(obj, name.c_str()) > 0) {
    a = Id(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), context, "open " + what));
  } else {
    Id sp = scalarOrSimple({}, context);
    a = Id(check(H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT), context,
                 "create " + what));
  }
  checkStatus(H5Awrite(a, H5T_NATIVE_LLONG, &value), context, "write " + what);
}

void writeDoubleAttribute(hid_t obj, const std::string& name, const std::vector<double>& value,
                          const std::string& context)
{
  const std::string what = "attribute '" + name + "'";
  if (H5Aexists(obj, name.c_str()) > 0) checkStatus(H5Adelete(obj, name.c_str()), context, "delete " + what);
  Id sp = value.size() == 1 ? scalarOrSimple({}, context) : scalarOrSimple({value.size()}, context);
  Id a(check(H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT), context,
             "create " + what));
  checkStatus(H5Awrite(a, H5T_NATIVE_DOUBLE, value.data()), context, "write " + what);
}

void writeStrings(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                  const std::string& context)
{
  Id t = stringType();
  Id sp = scalarOrSimple({values.size()}, context);
  // intermediate groups as needed ("cuts/row_names")
  Id lcpl(check(H5Pcreate(H5P_LINK_CREATE), context, "H5Pcreate"));
  checkStatus(H5Pset_create_intermediate_group(lcpl, 1), context, "H5Pset_create_intermediate_group");
  Id d(check(H5Dcreate2(loc, name.c_str(), t, sp, lcpl, H5P_DEFAULT, H5P_DEFAULT), context,
             "create dataset '" + name + "'"));
  std::vector<const char*> p(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) p[i] = values[i].c_str();
  if (!values.empty())
    checkStatus(H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), context,
                "write dataset '" + name + "'");
}

void writeString(hid_t loc, const std::string& name, const std::string& value,
                 const std::string& context)
{
  Id t = stringType();
  Id sp = scalarOrSimple({}, context);
  Id d(check(H5Dcreate2(loc, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), context,
             "create dataset '" + name + "'"));
  const char* p = value.c_str();
  checkStatus(H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), context,
              "write dataset '" + name + "'");
}

namespace {

// one numeric dataset of the given file and memory types
void writeArray(hid_t loc, const std::string& name, hid_t fileType, hid_t memType, const void* data,
                const std::vector<hsize_t>& dims, const std::string& context)
{
  Id sp = scalarOrSimple(dims, context);
  Id d(check(H5Dcreate2(loc, name.c_str(), fileType, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), context,
             "create dataset '" + name + "'"));
  if (data)
    checkStatus(H5Dwrite(d, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), context,
                "write dataset '" + name + "'");
}

}  // namespace

void writeInts(hid_t loc, const std::string& name, const std::vector<int>& values,
               const std::vector<hsize_t>& dims, const std::string& context)
{
  writeArray(loc, name, H5T_STD_I32LE, H5T_NATIVE_INT, values.empty() ? nullptr : values.data(), dims, context);
}

void writeDoubles(hid_t loc, const std::string& name, const std::vector<double>& values,
                  const std::vector<hsize_t>& dims, const std::string& context)
{
  writeArray(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.empty() ? nullptr : values.data(), dims,
             context);
}

std::vector<hsize_t> extent(hid_t space)
{
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank <= 0) return {};
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

std::string readStringAttribute(hid_t obj, const std::string& name, const std::string& context)
{
  const std::string what = "attribute '" + name + "'";
  Id a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), context, "open " + what));
  Id t(check(H5Aget_type(a), context, "type of " + what));
  Id sp(check(H5Aget_space(a), context, "space of " + what));
  auto v = readStrings(
      t, sp, [&](hid_t mt, void* buf) { return H5Aread(a, mt, buf); }, context, what);
  return v.empty() ? std::string() : v.front();
}

std::vector<double> readDoubleAttribute(hid_t obj, const std::string& name,
                                        const std::string& context)
{
  const std::string what = "attribute '" + name + "'";
  Id a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), context, "open " + what));
  Id sp(check(H5Aget_space(a), context, "space of " + what));
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  std::vector<double> v(n > 0 ? static_cast<std::size_t>(n) : 0);
  if (!v.empty()) checkStatus(H5Aread(a, H5T_NATIVE_DOUBLE, v.data()), context, "read " + what);
  return v;
}

long long readIntAttribute(hid_t obj, const std::string& name, const std::string& context)
{
  const std::string what = "attribute '" + name + "'";
  Id a(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), context, "open " + what));
  long long v = 0;
  checkStatus(H5Aread(a, H5T_NATIVE_LLONG, &v), context, "read " + what);
  return v;
}

std::vector<std::string> readStringDataset(hid_t dset, const std::string& context)
{
  Id t(check(H5Dget_type(dset), context, "H5Dget_type"));
  Id sp(check(H5Dget_space(dset), context, "H5Dget_space"));
  return readStrings(
      t, sp, [&](hid_t mt, void* buf) { return H5Dread(dset, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); },
      context, "string dataset");
}

}  // namespace catena::results::detail
