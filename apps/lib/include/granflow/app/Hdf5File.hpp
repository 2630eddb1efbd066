#pragma once
// A thin RAII layer over the HDF5 C API: groups, double datasets of any rank, string and
// number attributes. Every failure becomes an InputError naming the file and object.
#include <filesystem>
#include <string>
#include <vector>

namespace granflow::app {

struct FileLayout;

class Hdf5Writer {
 public:
  /// Creates (truncates) the file.
  explicit Hdf5Writer(const std::filesystem::path& file);
  /// The same for a documented output (OutputLayout.hpp): the root gets `layout`, every dataset
  /// its `units` and `description`, and a dataset the layout does not list is a std::logic_error.
  Hdf5Writer(const std::filesystem::path& file, const FileLayout& layout);
  ~Hdf5Writer();
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  /// Creates the group and any missing parents ("/a/b").
  void group(const std::string& path);
  /// A double dataset; dims empty means 1-D of data.size(). Parents are created.
  void dataset(const std::string& path, const std::vector<double>& data,
               std::vector<unsigned long long> dims = {});
  void attribute(const std::string& object, const std::string& name, const std::string& value);
  void attribute(const std::string& object, const std::string& name, double value);
  void close();

 private:
  std::filesystem::path file_;
  long long id_ = -1;
  const FileLayout* layout_ = nullptr;
};

class Hdf5Reader {
 public:
  explicit Hdf5Reader(const std::filesystem::path& file);
  ~Hdf5Reader();
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

  bool exists(const std::string& path) const;
  std::vector<double> dataset(const std::string& path,
                              std::vector<unsigned long long>* dims = nullptr) const;
  bool hasAttribute(const std::string& object, const std::string& name) const;
  std::string stringAttribute(const std::string& object, const std::string& name) const;
  double realAttribute(const std::string& object, const std::string& name) const;
  /// Every group and dataset below the root ("/a", "/a/b"), in name order, datasets flagged.
  struct Object {
    std::string path;
    bool dataset = false;
  };
  std::vector<Object> objects() const;
  /// The names of an object's attributes, in name order.
  std::vector<std::string> attributeNames(const std::string& object) const;
  /// An attribute as text: strings as they are, numbers to 17 digits.
  std::string attributeText(const std::string& object, const std::string& name) const;
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  long long id_ = -1;
};

}  // namespace granflow::app
