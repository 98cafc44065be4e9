// A libFuzzer custom mutator for fuzz targets whose input is an HDF5 file (fuzz_snapshot,
// fuzz_output): most mutations change what the file holds, through the HDF5 library, so that
// the result is a well-formed file that gets past HDF5 to the reader's own checks: an
// attribute's value, type or length, a scene text edited as text, one value of a dataset, its
// shape or its type, an attribute or a link removed. One in sixteen, and every input HDF5 cannot
// open, gets libFuzzer's byte mutations instead, for the files HDF5 itself must refuse (few: on
// those, HDF5 1.10.8 often hangs for good in its global heap, which costs the -timeout each).
// Only in the libFuzzer build (LLVMFuzzerMutate is libFuzzer's).

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

using Random = std::minstd_rand;

std::size_t pick(Random& rng, std::size_t count) {
  return std::uniform_int_distribution<std::size_t>(0, count - 1)(rng);
}

/// A value that checks tend to get wrong: bounds, signs, non-finite numbers, sizes near `n`.
double interesting_number(Random& rng, double n) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double values[] = {0.0,      -0.0,         1.0,           -1.0,         0.5,    2.0,     n,    n - 1.0,
                           n + 1.,   1e-300,       -1e-300,       1e300,        -1e300, inf,     -inf, std::nan(""),
                           4.9e-324, 2147483647.0, -2147483648.0, 4294967296.0, 9.3e18, -9.3e18, 1e-5, 0.3};
  if (rng() % 4 == 0) return n * std::ldexp(double(rng()) / double(Random::max()), int(pick(rng, 40)) - 20);
  return values[pick(rng, std::size(values))];
}

/// An open HDF5 library object that closes itself.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

struct Objects {
  std::vector<std::string> datasets, groups, all;
};

herr_t collect(hid_t, const char* name, const H5O_info_t* info, void* data) {
  auto& objects = *static_cast<Objects*>(data);
  objects.all.emplace_back(name);
  if (info->type == H5O_TYPE_DATASET) objects.datasets.emplace_back(name);
  if (info->type == H5O_TYPE_GROUP && std::strcmp(name, ".") != 0) objects.groups.emplace_back(name);
  return 0;
}

herr_t collect_attribute(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

/// A file type and its values, as double (numbers) or as text (strings).
struct Values {
  H5T_class_t type_class = H5T_FLOAT;
  hid_t memory_type = H5T_NATIVE_DOUBLE;
  std::vector<hsize_t> dims;
  std::vector<double> numbers;
  std::string text;
};

hid_t random_number_type(Random& rng) {
  const hid_t types[] = {H5T_NATIVE_DOUBLE, H5T_NATIVE_FLOAT, H5T_NATIVE_INT32, H5T_NATIVE_INT64, H5T_NATIVE_UINT64};
  return types[pick(rng, std::size(types))];
}

/// Writes `text` as a scalar variable-length string attribute `name` of `owner`, replacing it.
void write_string_attribute(hid_t file, const std::string& owner, const std::string& name, const std::string& text) {
  H5Adelete_by_name(file, owner.c_str(), name.c_str(), H5P_DEFAULT);
  const Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, H5T_VARIABLE);
  H5Tset_cset(type.id, H5T_CSET_UTF8);
  const Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  const Handle attribute{
      H5Acreate_by_name(file, owner.c_str(), name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose};
  const char* chars = text.c_str();
  if (attribute.id >= 0) H5Awrite(attribute.id, type.id, &chars);
}

/// Writes `numbers` in `memory_type` as the attribute `name` of `owner` (scalar if one value), replacing it.
void write_number_attribute(hid_t file, const std::string& owner, const std::string& name, hid_t memory_type,
                            const std::vector<double>& numbers) {
  H5Adelete_by_name(file, owner.c_str(), name.c_str(), H5P_DEFAULT);
  const hsize_t count = numbers.size();
  const Handle space{count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr), H5Sclose};
  const Handle attribute{H5Acreate_by_name(file, owner.c_str(), name.c_str(), memory_type, space.id, H5P_DEFAULT,
                                           H5P_DEFAULT, H5P_DEFAULT),
                         H5Aclose};
  if (attribute.id >= 0 && count > 0) H5Awrite(attribute.id, H5T_NATIVE_DOUBLE, numbers.data());
}

void mutate_attribute(hid_t file, const std::string& owner, Random& rng, std::size_t max_size) {
  std::vector<std::string> names;
  hsize_t index = 0;
  H5Aiterate_by_name(file, owner.c_str(), H5_INDEX_NAME, H5_ITER_INC, &index, collect_attribute, &names, H5P_DEFAULT);
  if (names.empty()) return;
  const std::string name = names[pick(rng, names.size())];
  const Handle attribute{H5Aopen_by_name(file, owner.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (attribute.id < 0) return;
  const Handle type{H5Aget_type(attribute.id), H5Tclose};
  const Handle space{H5Aget_space(attribute.id), H5Sclose};
  const hssize_t count = H5Sget_simple_extent_npoints(space.id);
  const bool is_string = H5Tget_class(type.id) == H5T_STRING;
  switch (rng() % 4) {
    case 0:  // gone
      H5Adelete_by_name(file, owner.c_str(), name.c_str(), H5P_DEFAULT);
      return;
    case 1:  // a string (of the text of a number, or of nothing)
      write_string_attribute(file, owner, name, rng() % 2 ? "" : std::to_string(interesting_number(rng, 1.0)));
      return;
    default:
      break;
  }
  if (is_string && count == 1 && H5Tis_variable_str(type.id) > 0) {  // the text edited as bytes
    char* chars = nullptr;
    const Handle memory{H5Tget_native_type(type.id, H5T_DIR_ASCEND), H5Tclose};
    if (H5Aread(attribute.id, memory.id, &chars) < 0) return;
    std::string text = chars && *chars ? chars : " ";  // LLVMFuzzerMutate takes at least one byte
    H5free_memory(chars);
    const std::size_t size = text.size();
    text.resize(std::max<std::size_t>(2 * size + 16, 64));
    text.resize(
        LLVMFuzzerMutate(reinterpret_cast<std::uint8_t*>(text.data()), size, std::min(text.size(), max_size / 2)));
    text.erase(std::find(text.begin(), text.end(), '\0'), text.end());
    write_string_attribute(file, owner, name, text);
    return;
  }
  // Numbers: one value changed, or new values of another type and count.
  std::vector<double> numbers(std::size_t(std::max<hssize_t>(count, 0)));
  if (!is_string && !numbers.empty() && H5Aread(attribute.id, H5T_NATIVE_DOUBLE, numbers.data()) < 0) return;
  hid_t memory_type = H5T_NATIVE_DOUBLE;
  if (is_string || numbers.empty() || rng() % 3 == 0) {
    numbers.resize(pick(rng, 4));
    memory_type = random_number_type(rng);
  } else {
    const Handle native{H5Tget_native_type(type.id, H5T_DIR_ASCEND), H5Tclose};
    memory_type = H5Tequal(native.id, H5T_NATIVE_INT32) > 0    ? H5T_NATIVE_INT32
                  : H5Tequal(native.id, H5T_NATIVE_INT64) > 0  ? H5T_NATIVE_INT64
                  : H5Tequal(native.id, H5T_NATIVE_UINT64) > 0 ? H5T_NATIVE_UINT64
                                                               : H5T_NATIVE_DOUBLE;
  }
  for (double& value : numbers)
    if (numbers.size() == 1 || rng() % 2) value = interesting_number(rng, value);
  write_number_attribute(file, owner, name, memory_type, numbers);
}

/// The dataset's shape and values, as double.
bool read_dataset(hid_t file, const std::string& name, Values& v) {
  const Handle set{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (set.id < 0) return false;
  const Handle type{H5Dget_type(set.id), H5Tclose};
  v.type_class = H5Tget_class(type.id);
  if (v.type_class != H5T_FLOAT && v.type_class != H5T_INTEGER) return false;
  const Handle space{H5Dget_space(set.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 0) return false;
  v.dims.resize(std::size_t(rank));
  H5Sget_simple_extent_dims(space.id, v.dims.data(), nullptr);
  const hssize_t count = H5Sget_simple_extent_npoints(space.id);
  if (count < 0 || count > (1 << 20)) return false;
  v.numbers.resize(std::size_t(count));
  const Handle native{H5Tget_native_type(type.id, H5T_DIR_ASCEND), H5Tclose};
  v.memory_type = H5Tequal(native.id, H5T_NATIVE_FLOAT) > 0    ? H5T_NATIVE_FLOAT
                  : H5Tequal(native.id, H5T_NATIVE_INT32) > 0  ? H5T_NATIVE_INT32
                  : H5Tequal(native.id, H5T_NATIVE_INT64) > 0  ? H5T_NATIVE_INT64
                  : H5Tequal(native.id, H5T_NATIVE_UINT64) > 0 ? H5T_NATIVE_UINT64
                                                               : H5T_NATIVE_DOUBLE;
  return count == 0 || H5Dread(set.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.numbers.data()) >= 0;
}

/// Replaces the dataset `name` by one of `v`'s shape, type and values (copied cyclically).
void write_dataset(hid_t file, const std::string& name, const Values& v) {
  H5Ldelete(file, name.c_str(), H5P_DEFAULT);
  const Handle space{
      v.dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(int(v.dims.size()), v.dims.data(), nullptr), H5Sclose};
  const Handle links{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
  H5Pset_create_intermediate_group(links.id, 1);
  const Handle set{H5Dcreate2(file, name.c_str(), v.memory_type, space.id, links.id, H5P_DEFAULT, H5P_DEFAULT),
                   H5Dclose};
  hsize_t count = 1;
  for (const hsize_t extent : v.dims) count *= extent;
  if (set.id < 0 || count == 0 || v.numbers.empty() || count > (1 << 20)) return;
  std::vector<double> values(count);
  for (std::size_t k = 0; k < values.size(); ++k) values[k] = v.numbers[k % v.numbers.size()];
  H5Dwrite(set.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
}

void mutate_dataset(hid_t file, const std::string& name, Random& rng) {
  Values v;
  if (!read_dataset(file, name, v)) return;
  switch (rng() % 6) {
    case 0:  // gone
      H5Ldelete(file, name.c_str(), H5P_DEFAULT);
      return;
    case 1:  // another shape: a dimension changed, added or dropped
      if (!v.dims.empty() && rng() % 3 == 0)
        v.dims.erase(v.dims.begin() + std::ptrdiff_t(pick(rng, v.dims.size())));
      else if (rng() % 3 == 0 || v.dims.empty())
        v.dims.insert(v.dims.begin() + std::ptrdiff_t(pick(rng, v.dims.size() + 1)), 1 + pick(rng, 3));
      else {
        hsize_t& extent = v.dims[pick(rng, v.dims.size())];
        const hsize_t changed[] = {0, 1, extent > 0 ? extent - 1 : 0, extent + 1, 2 * extent};
        extent = changed[pick(rng, std::size(changed))];
      }
      break;
    case 2:  // another type
      v.memory_type = random_number_type(rng);
      break;
    default: {  // a few values changed
      if (v.numbers.empty()) return;
      const std::size_t changes = 1 + pick(rng, 3);
      for (std::size_t c = 0; c < changes; ++c) {
        double& value = v.numbers[pick(rng, v.numbers.size())];
        value = rng() % 4 ? interesting_number(rng, value) : v.numbers[pick(rng, v.numbers.size())];
      }
    }
  }
  write_dataset(file, name, v);
}

/// The mutated image of `data`, or nothing if HDF5 cannot open it or it grows past max_size.
std::vector<char> mutated_file(const std::uint8_t* data, std::size_t size, std::size_t max_size, Random& rng) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const Handle access{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  H5Pset_fapl_core(access.id, 1 << 16, 0);
  H5Pset_file_locking(access.id, 0, 1);
  std::vector<std::uint8_t> bytes(data, data + size);  // HDF5 copies the image; it may not be const
  if (size == 0 || H5Pset_file_image(access.id, bytes.data(), size) < 0) return {};
  const Handle file{H5Fopen("mutated.h5", H5F_ACC_RDWR, access.id), H5Fclose};
  if (file.id < 0) return {};
  Objects objects;
  if (H5Ovisit2(file.id, H5_INDEX_NAME, H5_ITER_INC, collect, &objects, H5O_INFO_BASIC) < 0) return {};
  const std::size_t mutations = 1 + pick(rng, 2);
  for (std::size_t m = 0; m < mutations; ++m) {
    const unsigned what = rng() % 8;
    if (what < 4)
      mutate_attribute(file.id, objects.all[pick(rng, objects.all.size())], rng, max_size);
    else if (what < 7 && !objects.datasets.empty())
      mutate_dataset(file.id, objects.datasets[pick(rng, objects.datasets.size())], rng);
    else if (!objects.groups.empty())
      H5Ldelete(file.id, objects.groups[pick(rng, objects.groups.size())].c_str(), H5P_DEFAULT);
  }
  if (H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0) return {};
  const ssize_t image_size = H5Fget_file_image(file.id, nullptr, 0);
  if (image_size <= 0 || std::size_t(image_size) > max_size) return {};
  std::vector<char> image(static_cast<std::size_t>(image_size));
  if (H5Fget_file_image(file.id, image.data(), image.size()) < 0) return {};
  return image;
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  Random rng(seed);
  if (rng() % 16 != 0) {
    const std::vector<char> image = mutated_file(data, size, max_size, rng);
    if (!image.empty()) {
      std::memcpy(data, image.data(), image.size());
      return image.size();
    }
  }
  return LLVMFuzzerMutate(data, size, max_size);
}
