#pragma once
// A thin layer over the HDF5 C API for the files the solver writes and reads (output,
// checkpoint): identifiers that close themselves, typed datasets and attributes, and datasets
// that grow along their first dimension. HDF5's automatic error printing is switched off; every
// failure becomes a grt::FileError naming the file and the object, with HDF5's own reason.

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "solver/io/file_io.hpp"

namespace grt::h5 {

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);
  Id() = default;
  Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Id(Id&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = H5I_INVALID_HID; }
  Id& operator=(Id&& other) noexcept;
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  ~Id() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now and reports HDF5's status (negative on failure).
  herr_t close();
  /// Closes, ignoring failure (destructors, clean-up after an error).
  void reset() noexcept;

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// How values of T are stored: a fixed little-endian file type, read and written through the
/// native memory type. The two are the same on x86-64 and arm64, so values round-trip bitwise.
template <class T>
struct Type;
template <>
struct Type<double> {
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
};
template <>
struct Type<float> {
  static hid_t memory() { return H5T_NATIVE_FLOAT; }
  static hid_t file() { return H5T_IEEE_F32LE; }
};
template <>
struct Type<std::int64_t> {
  static hid_t memory() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
};
template <>
struct Type<std::uint64_t> {
  static hid_t memory() { return H5T_NATIVE_UINT64; }
  static hid_t file() { return H5T_STD_U64LE; }
};
template <>
struct Type<std::int32_t> {
  static hid_t memory() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
};

using Shape = std::vector<hsize_t>;

/// Throws FileError "<file>: <object>: <what> (HDF5: <its reason>)" and clears HDF5's error stack.
[[noreturn]] void fail(const std::string& file, const std::string& object, const std::string& what);
/// Returns `id_or_status` unless it is negative (HDF5's failure), then fail()s.
hid_t check(hid_t id_or_status, const std::string& file, const std::string& object, const std::string& what);

/// An open HDF5 file. Object names are absolute paths ("/fields/pressure"); writing a dataset
/// creates the groups on its path. Attributes are addressed by their owner's path ("/" = file).
class File {
 public:
  enum class Mode {
    create_exclusive,  ///< fail if the file exists (it is then left untouched)
    create_truncate,   ///< replace an existing file
    read_only,
    /// An existing file, to change it. Takes the file lock (where the file system has locks), so
    /// it fails rather than change a file that another HDF5 program holds open with a lock.
    read_write,
    /// Held in memory only (the path just names it); take its bytes with image(). The disk is
    /// then written by plain POSIX calls, so a full disk cannot leave HDF5 half-way.
    create_in_memory,
  };
  File(const std::string& path, Mode mode);
  File(File&&) = default;
  File& operator=(File&&) = default;

  const std::string& path() const { return path_; }
  hid_t id() const { return id_.get(); }
  bool is_open() const { return id_.valid(); }
  /// Writes everything HDF5 holds in memory for this file to it (H5Fflush).
  void flush();
  /// Flushes and closes; throws FileError if HDF5 cannot.
  void close();
  /// The bytes of the file as it would be on disk (for create_in_memory).
  std::vector<char> image();

  bool exists(const std::string& name) const;
  void create_group(const std::string& name);
  /// Removes the link `name` (a dataset, or a group with everything in it). HDF5 does not give
  /// the space back: the file keeps its size (h5repack makes a compact copy).
  void remove(const std::string& name);
  /// Renames the link `from` to `to` (which must not exist), e.g. to put a group in place.
  void move(const std::string& from, const std::string& to);
  /// Names of the links in a group, in increasing name order.
  std::vector<std::string> member_names(const std::string& group) const;
  Shape shape(const std::string& dataset) const;
  /// Creates `view`, a virtual dataset (HDF5 ≥ 1.10) that reads as row `row` of the dataset
  /// `source` of this file, in `shape` (as many elements as a row of `source`), with the type
  /// of `source` and no data of its own. For readers that take whole datasets only (ParaView's
  /// Xdmf3 readers cannot read an XDMF HyperSlab).
  void create_row_view(const std::string& view, const std::string& source, hsize_t row, const Shape& view_shape);

  template <class T>
  void write(const std::string& dataset, const T* values, const Shape& shape) {
    write_raw(dataset, Type<T>::memory(), Type<T>::file(), values, shape);
  }
  /// Every value of the dataset, row-major. Throws FileError if require_stored() does.
  template <class T>
  std::vector<T> read(const std::string& dataset) const {
    const Shape dims = shape(dataset);
    require_stored(dataset, 0, dims.empty() ? 1 : dims[0]);
    std::vector<T> values(element_count(dims));
    read_raw(dataset, Type<T>::memory(), values.data(), values.size());
    return values;
  }
  /// Rows first_row .. first_row + row_count − 1 along the first dimension, into `values`
  /// (row_count × the elements of one row). Throws FileError if require_stored() does.
  template <class T>
  void read_rows(const std::string& dataset, hsize_t first_row, hsize_t row_count, T* values) const {
    read_rows_raw(dataset, Type<T>::memory(), first_row, row_count, values);
  }

  void set_attribute(const std::string& owner, const std::string& name, const std::string& value);
  void set_attribute(const std::string& owner, const std::string& name, const std::vector<std::string>& values);
  template <class T>
  void set_attribute(const std::string& owner, const std::string& name, const std::vector<T>& values) {
    set_attribute_raw(owner, name, Type<T>::memory(), Type<T>::file(), values.data(), values.size());
  }
  template <class T>
  void set_attribute(const std::string& owner, const std::string& name, T value) {
    set_attribute(owner, name, std::vector<T>{value});
  }

  /// Throws FileError unless the file holds the values of rows first_row .. first_row + row_count − 1
  /// of the dataset (the whole of a scalar one) as data written to it, not the fill values HDF5
  /// makes up for storage never written, and uncompressed data fits in the file. A shape is a
  /// number in a header, which any file may claim: checked before a read allocates, this bounds
  /// the allocation by what the file holds (for compressed chunks, by their size when inflated).
  void require_stored(const std::string& dataset, hsize_t first_row, hsize_t row_count) const;

  bool has_attribute(const std::string& owner, const std::string& name) const;
  std::string string_attribute(const std::string& owner, const std::string& name) const;
  template <class T>
  std::vector<T> attribute_values(const std::string& owner, const std::string& name) const {
    std::vector<T> values(attribute_size(owner, name));
    read_attribute_raw(owner, name, Type<T>::memory(), values.data());
    return values;
  }
  /// A scalar attribute, or the single element of a one-element array attribute.
  template <class T>
  T attribute(const std::string& owner, const std::string& name) const {
    const auto values = attribute_values<T>(owner, name);
    if (values.size() != 1) fail(owner + " attribute " + name, "expected one value");
    return values[0];
  }

  [[noreturn]] void fail(const std::string& object, const std::string& what) const { h5::fail(path_, object, what); }
  hid_t check(hid_t id, const std::string& object, const std::string& what) const {
    return h5::check(id, path_, object, what);
  }

  static hsize_t element_count(const Shape& shape);

 private:
  void write_raw(const std::string& dataset, hid_t memory_type, hid_t file_type, const void* values,
                 const Shape& shape);
  void read_raw(const std::string& dataset, hid_t memory_type, void* values, std::size_t count) const;
  void read_rows_raw(const std::string& dataset, hid_t memory_type, hsize_t first_row, hsize_t row_count,
                     void* values) const;
  void set_attribute_raw(const std::string& owner, const std::string& name, hid_t memory_type, hid_t file_type,
                         const void* values, std::size_t count);
  std::size_t attribute_size(const std::string& owner, const std::string& name) const;
  void read_attribute_raw(const std::string& owner, const std::string& name, hid_t memory_type, void* values) const;
  Id open_attribute(const std::string& owner, const std::string& name) const;
  Id new_attribute(const std::string& owner, const std::string& name, hid_t type, hid_t space);

  std::string path_;
  Id id_;
};

/// A dataset of shape (rows, row_shape...) that grows along its first dimension (unlimited),
/// chunked along it so that appending a row touches only the chunks of that row.
class ExtendibleDataset {
 public:
  template <class T>
  static ExtendibleDataset create(File& file, const std::string& name, const Shape& row_shape) {
    return ExtendibleDataset(file, name, Type<T>::memory(), Type<T>::file(), row_shape);
  }

  /// Appends `row_count` rows, each row_elements() values, contiguous in `values`.
  void append(const void* values, hsize_t row_count);
  hsize_t rows() const { return rows_; }
  hsize_t row_elements() const { return File::element_count(row_shape_); }
  const std::string& name() const { return name_; }
  /// Whether rows are passed as values of T (so a caller cannot append doubles to an int column).
  template <class T>
  bool holds() const {
    return H5Tequal(memory_type_, Type<T>::memory()) > 0;
  }

 private:
  ExtendibleDataset(File& file, const std::string& name, hid_t memory_type, hid_t file_type, const Shape& row_shape);

  std::string file_path_;
  std::string name_;
  Id dataset_;
  hid_t memory_type_;
  Shape row_shape_;
  hsize_t rows_ = 0;
};

}  // namespace grt::h5
