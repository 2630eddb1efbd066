#include "granflow/app/Hdf5File.hpp"

#include <algorithm>

#include <hdf5.h>

#include <cstdio>

#include <stdexcept>

#include "granflow/app/InputError.hpp"
#include "granflow/app/OutputLayout.hpp"

namespace granflow::app {
namespace {

void quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::string errorOf(const std::filesystem::path& f, const std::string& what) {
  return f.string() + ": HDF5: " + what;
}

void ensureParents(hid_t file, const std::string& path, bool includeLast) {
  std::size_t pos = 1;
  while (true) {
    const auto next = path.find('/', pos);
    if (next == std::string::npos && !includeLast) break;
    const std::string sub = path.substr(0, next == std::string::npos ? path.size() : next);
    if (!sub.empty() && sub != "/" && H5Lexists(file, sub.c_str(), H5P_DEFAULT) <= 0) {
      const hid_t g = H5Gcreate2(file, sub.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (g < 0) throw InputError("cannot create group " + sub);
      H5Gclose(g);
    }
    if (next == std::string::npos) break;
    pos = next + 1;
  }
}

}  // namespace

Hdf5Writer::Hdf5Writer(const std::filesystem::path& file) : file_(file) {
  quiet();
  id_ = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id_ < 0) throw InputError(errorOf(file, "cannot create file"));
}

Hdf5Writer::Hdf5Writer(const std::filesystem::path& file, const FileLayout& layout) : Hdf5Writer(file) {
  layout_ = &layout;
  attribute("/", "layout", layout.id + " (docs/output-layouts.md)");
}

Hdf5Writer::~Hdf5Writer() {
  if (id_ >= 0) H5Fclose(static_cast<hid_t>(id_));
}

void Hdf5Writer::close() {
  if (id_ >= 0 && H5Fclose(static_cast<hid_t>(id_)) < 0) {
    id_ = -1;
    throw InputError(errorOf(file_, "cannot close file"));
  }
  id_ = -1;
}

void Hdf5Writer::group(const std::string& path) {
  try {
    ensureParents(static_cast<hid_t>(id_), path, true);
  } catch (const InputError& e) {
    throw InputError(errorOf(file_, e.what()));
  }
}

void Hdf5Writer::dataset(const std::string& path, const std::vector<double>& data,
                         std::vector<unsigned long long> dims) {
  const DatasetDoc* doc = layout_ ? layout_->find(path) : nullptr;
  if (layout_ && !doc)
    throw std::logic_error(file_.string() + ": dataset " + path + " is not in the layout " + layout_->id +
                           " (document it in apps/lib/src/OutputLayout.cpp)");
  const hid_t f = static_cast<hid_t>(id_);
  try {
    ensureParents(f, path, false);
  } catch (const InputError& e) {
    throw InputError(errorOf(file_, e.what()));
  }
  if (dims.empty()) dims.push_back(data.size());
  unsigned long long count = 1;
  for (auto d : dims) count *= d;
  if (count != data.size()) throw InputError(errorOf(file_, path + ": dimensions do not match the data"));
  std::vector<hsize_t> hd(dims.begin(), dims.end());
  const hid_t space = H5Screate_simple(static_cast<int>(hd.size()), hd.data(), nullptr);
  // Large datasets (2-D maps and snapshots: mostly zeros outside the flow) are stored
  // deflated, in chunks of one snapshot (or of 64 Ki values for a 1-D array).
  hid_t create = H5P_DEFAULT;
  if (count >= (1ull << 16)) {
    std::vector<hsize_t> chunk(hd);
    if (chunk.size() == 1) chunk[0] = std::min<hsize_t>(chunk[0], 1u << 16);
    for (std::size_t k = 0; k + 2 < chunk.size(); ++k) chunk[k] = 1;
    create = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(create, static_cast<int>(chunk.size()), chunk.data());
    H5Pset_shuffle(create);
    H5Pset_deflate(create, 4);
  }
  const hid_t ds = H5Dcreate2(f, path.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, create, H5P_DEFAULT);
  if (create != H5P_DEFAULT) H5Pclose(create);
  herr_t st = ds < 0 ? -1 : 0;
  if (ds >= 0 && count > 0)
    st = H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(space);
  if (st < 0) throw InputError(errorOf(file_, "cannot write dataset " + path));
  if (doc) {
    attribute(path, "units", doc->units);
    attribute(path, "description", doc->description);
  }
}

void Hdf5Writer::attribute(const std::string& object, const std::string& name, const std::string& value) {
  const hid_t f = static_cast<hid_t>(id_);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size() + 1);
  H5Tset_strpad(type, H5T_STR_NULLTERM);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate_by_name(f, object.c_str(), name.c_str(), type, space, H5P_DEFAULT,
                                       H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = attr < 0 ? -1 : H5Awrite(attr, type, value.c_str());
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  if (st < 0) throw InputError(errorOf(file_, "cannot write attribute " + object + "@" + name));
}

void Hdf5Writer::attribute(const std::string& object, const std::string& name, double value) {
  const hid_t f = static_cast<hid_t>(id_);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate_by_name(f, object.c_str(), name.c_str(), H5T_IEEE_F64LE, space,
                                       H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = attr < 0 ? -1 : H5Awrite(attr, H5T_NATIVE_DOUBLE, &value);
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  if (st < 0) throw InputError(errorOf(file_, "cannot write attribute " + object + "@" + name));
}

Hdf5Reader::Hdf5Reader(const std::filesystem::path& file) : file_(file) {
  quiet();
  requireRegularFile(file, "file");
  if (H5Fis_hdf5(file.c_str()) <= 0) throw InputError(file.string() + ": not an HDF5 file");
  id_ = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id_ < 0) throw InputError(errorOf(file, "cannot open (truncated or corrupt?)"));
}

Hdf5Reader::~Hdf5Reader() {
  if (id_ >= 0) H5Fclose(static_cast<hid_t>(id_));
}

bool Hdf5Reader::exists(const std::string& path) const {
  const hid_t f = static_cast<hid_t>(id_);
  // Check each component: H5Lexists fails on a missing intermediate group.
  std::size_t pos = 1;
  while (true) {
    const auto next = path.find('/', pos);
    const std::string sub = path.substr(0, next == std::string::npos ? path.size() : next);
    if (H5Lexists(f, sub.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

std::vector<double> Hdf5Reader::dataset(const std::string& path,
                                        std::vector<unsigned long long>* dims) const {
  if (!exists(path)) throw InputError(errorOf(file_, "missing dataset " + path));
  const hid_t ds = H5Dopen2(static_cast<hid_t>(id_), path.c_str(), H5P_DEFAULT);
  if (ds < 0) throw InputError(errorOf(file_, "cannot open dataset " + path));
  const hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> hd(static_cast<std::size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space, hd.data(), nullptr);
  hsize_t count = 1;
  for (auto d : hd) count *= d;
  std::vector<double> out(count);
  herr_t st = count > 0 ? H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) : 0;
  H5Sclose(space);
  H5Dclose(ds);
  if (st < 0) throw InputError(errorOf(file_, "cannot read dataset " + path));
  if (dims) dims->assign(hd.begin(), hd.end());
  return out;
}

bool Hdf5Reader::hasAttribute(const std::string& object, const std::string& name) const {
  return exists(object) && H5Aexists_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::string Hdf5Reader::stringAttribute(const std::string& object, const std::string& name) const {
  const hid_t f = static_cast<hid_t>(id_);
  if (H5Aexists_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
    throw InputError(errorOf(file_, "missing attribute " + object + "@" + name));
  const hid_t attr = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  const std::size_t size = H5Tget_size(type);
  std::string out(size, '\0');
  const hid_t mem = H5Tcopy(H5T_C_S1);
  H5Tset_size(mem, size);
  const herr_t st = H5Aread(attr, mem, out.data());
  H5Tclose(mem);
  H5Tclose(type);
  H5Aclose(attr);
  if (st < 0) throw InputError(errorOf(file_, "cannot read attribute " + object + "@" + name));
  while (!out.empty() && out.back() == '\0') out.pop_back();
  return out;
}

double Hdf5Reader::realAttribute(const std::string& object, const std::string& name) const {
  const hid_t f = static_cast<hid_t>(id_);
  if (H5Aexists_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT) <= 0)
    throw InputError(errorOf(file_, "missing attribute " + object + "@" + name));
  const hid_t attr = H5Aopen_by_name(f, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  double value = 0.0;
  const herr_t st = attr < 0 ? -1 : H5Aread(attr, H5T_NATIVE_DOUBLE, &value);
  if (attr >= 0) H5Aclose(attr);
  if (st < 0) throw InputError(errorOf(file_, "cannot read attribute " + object + "@" + name));
  return value;
}

namespace {

herr_t collectLink(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto* out = static_cast<std::vector<Hdf5Reader::Object>*>(data);
  const hid_t obj = H5Oopen(group, name, H5P_DEFAULT);
  if (obj < 0) return 0;  // a dangling link: not an object
  out->push_back({std::string("/") + name, H5Iget_type(obj) == H5I_DATASET});
  H5Oclose(obj);
  return 0;
}

herr_t collectAttribute(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

}  // namespace

std::vector<Hdf5Reader::Object> Hdf5Reader::objects() const {
  std::vector<Object> out;
  if (H5Lvisit(static_cast<hid_t>(id_), H5_INDEX_NAME, H5_ITER_INC, collectLink, &out) < 0)
    throw InputError(errorOf(file_, "cannot list the file's objects"));
  return out;
}

std::vector<std::string> Hdf5Reader::attributeNames(const std::string& object) const {
  std::vector<std::string> out;
  const hid_t obj = H5Oopen(static_cast<hid_t>(id_), object.c_str(), H5P_DEFAULT);
  if (obj < 0) throw InputError(errorOf(file_, "no object " + object));
  hsize_t at = 0;
  const herr_t st = H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &at, collectAttribute, &out);
  H5Oclose(obj);
  if (st < 0) throw InputError(errorOf(file_, "cannot list the attributes of " + object));
  return out;
}

std::string Hdf5Reader::attributeText(const std::string& object, const std::string& name) const {
  const hid_t attr = H5Aopen_by_name(static_cast<hid_t>(id_), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) throw InputError(errorOf(file_, "missing attribute " + object + "@" + name));
  const hid_t type = H5Aget_type(attr);
  const bool text = H5Tget_class(type) == H5T_STRING;
  H5Tclose(type);
  H5Aclose(attr);
  if (text) return stringAttribute(object, name);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", realAttribute(object, name));
  return buf;
}

}  // namespace granflow::app
