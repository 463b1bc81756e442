#pragma once
/// \file Results_Hdf5.hpp
/// Private HDF5 helpers of the results package (RAII ids, error text, string
/// and attribute I/O). Included only by the package's .cpp files: the public
/// headers stay free of HDF5.
#include <hdf5.h>

#include <string>
#include <vector>

namespace catena::results::detail {

/// Text of the HDF5 error stack (innermost messages), then clears it.
std::string hdf5ErrorText();

/// Silences HDF5's automatic error printing for the lifetime of the object.
class QuietErrors {
public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

/// Throws std::runtime_error "<context>: <what> (<HDF5 error stack>)".
[[noreturn]] void fail(const std::string& context, const std::string& what);

/// An HDF5 id closed on destruction (H5Idec_ref works for every id type).
class Id {
public:
  Id() = default;
  explicit Id(hid_t id) : id_(id) {}
  ~Id() { reset(); }
  Id(Id&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Id& operator=(Id&& o) noexcept
  {
    if (this != &o) {
      reset();
      id_ = o.id_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset()
  {
    if (id_ >= 0) H5Idec_ref(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t release()
  {
    const hid_t r = id_;
    id_ = H5I_INVALID_HID;
    return r;
  }

private:
  hid_t id_ = H5I_INVALID_HID;
};

/// Checks an id or status returned by HDF5.
hid_t check(hid_t id, const std::string& context, const std::string& what);
void checkStatus(herr_t status, const std::string& context, const std::string& what);

/// Variable-length UTF-8 string type.
Id stringType();

// writing (context names the file in error messages)
void writeStringAttribute(hid_t obj, const std::string& name, const std::string& value,
                          const std::string& context);
void writeIntAttribute(hid_t obj, const std::string& name, long long value,
                       const std::string& context);
void writeDoubleAttribute(hid_t obj, const std::string& name, const std::vector<double>& value,
                          const std::string& context);
void writeStrings(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                  const std::string& context);
void writeString(hid_t loc, const std::string& name, const std::string& value,
                 const std::string& context);
void writeInts(hid_t loc, const std::string& name, const std::vector<int>& values,
               const std::vector<hsize_t>& dims, const std::string& context);
void writeDoubles(hid_t loc, const std::string& name, const std::vector<double>& values,
                  const std::vector<hsize_t>& dims, const std::string& context);

// reading
std::vector<hsize_t> extent(hid_t dataset_or_attribute_space);
std::string readStringAttribute(hid_t obj, const std::string& name, const std::string& context);
std::vector<double> readDoubleAttribute(hid_t obj, const std::string& name,
                                        const std::string& context);
long long readIntAttribute(hid_t obj, const std::string& name, const std::string& context);
std::vector<std::string> readStringDataset(hid_t dset, const std::string& context);

}  // namespace catena::results::detail
