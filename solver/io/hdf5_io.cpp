#include "solver/io/hdf5_io.hpp"

#include <algorithm>
#include <limits>
#include <optional>

namespace grt::h5 {
namespace {

/// Before the first HDF5 call: no clean-up of HDF5 at process exit. After a file failed to
/// close (a write error while flushing, e.g. a full disk) HDF5 1.10 keeps a broken identifier
/// and its exit handler crashes on it; our files are flushed and closed by their owners instead.
/// Then, per call because it is per thread in a thread-safe build: HDF5 prints its error stack
/// to stderr by default; we turn failures into exceptions with its messages instead.
void prepare_library() {
  static const bool exit_handler_disabled = (H5dont_atexit(), true);
  (void)exit_handler_disabled;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

herr_t collect_message(unsigned, const H5E_error2_t* error, void* messages) {
  const char* text = (error->desc && *error->desc) ? error->desc : error->func_name;
  if (text) static_cast<std::vector<std::string>*>(messages)->emplace_back(text);
  return 0;
}

/// The innermost message (the actual cause, e.g. "errno = 2, No such file or directory") and
/// the outermost (what the API call was doing), then clears the stack.
std::string hdf5_reason() {
  std::vector<std::string> messages;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_message, &messages);
  H5Eclear2(H5E_DEFAULT);
  if (messages.empty()) return "";
  std::string reason = messages.front();
  if (messages.size() > 1 && messages.back() != messages.front()) reason = messages.back() + ": " + reason;
  for (char& c : reason)
    if (c == '\n') c = ' ';  // HDF5 breaks some messages over lines; ours are one line
  return " (HDF5: " + reason + ")";
}

/// Creates missing groups on the way to a new object.
Id link_creation_properties(const std::string& file, const std::string& object) {
  Id lcpl(check(H5Pcreate(H5P_LINK_CREATE), file, object, "cannot create link properties"), H5Pclose);
  check(H5Pset_create_intermediate_group(lcpl.get(), 1), file, object, "cannot set link properties");
  return lcpl;
}

Id simple_space(const Shape& shape, const std::string& file, const std::string& object) {
  const hid_t space =
      shape.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(int(shape.size()), shape.data(), nullptr);
  return Id(check(space, file, object, "cannot create dataspace"), H5Sclose);
}

Id variable_string_type(const std::string& file, const std::string& object) {
  Id type(check(H5Tcopy(H5T_C_S1), file, object, "cannot create string type"), H5Tclose);
  check(H5Tset_size(type.get(), H5T_VARIABLE), file, object, "cannot create string type");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), file, object, "cannot create string type");
  return type;
}

/// Rows per chunk: about 64 KiB per chunk, at least one row, at most 8192 rows. Small enough
/// that a short run wastes little on its last, partly filled chunk; one row per chunk for
/// frame data, so a frame is written and read as whole chunks.
hsize_t chunk_rows(hid_t file_type, const Shape& row_shape) {
  const hsize_t row_bytes = std::max<hsize_t>(1, H5Tget_size(file_type) * File::element_count(row_shape));
  return std::clamp<hsize_t>((hsize_t(64) << 10) / row_bytes, 1, 8192);
}

/// a × b, or nothing if that overflows.
std::optional<hsize_t> product(hsize_t a, hsize_t b) {
  if (b != 0 && a > std::numeric_limits<hsize_t>::max() / b) return std::nullopt;
  return a * b;
}

}  // namespace

void fail(const std::string& file, const std::string& object, const std::string& what) {
  const std::string where = object.empty() ? file : file + ": " + object;
  throw FileError(where + ": " + what + hdf5_reason());
}

hid_t check(hid_t id_or_status, const std::string& file, const std::string& object, const std::string& what) {
  if (id_or_status < 0) fail(file, object, what);
  return id_or_status;
}

Id& Id::operator=(Id&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = other.id_;
    closer_ = other.closer_;
    other.id_ = H5I_INVALID_HID;
  }
  return *this;
}

herr_t Id::close() {
  if (!valid()) return 0;
  const herr_t status = closer_(id_);
  id_ = H5I_INVALID_HID;
  return status;
}

void Id::reset() noexcept {
  if (close() < 0) H5Eclear2(H5E_DEFAULT);
}

File::File(const std::string& path, Mode mode) : path_(path) {
  prepare_library();
  Id fapl(check(H5Pcreate(H5P_FILE_ACCESS), "", "cannot create file access properties"), H5Pclose);
  // A new file's writer takes no file lock: with HDF5 1.10's locking a file open for writing
  // cannot be opened by anyone else until it is closed, and the output must be readable while
  // the run goes on (its writer flushes after every frame). Readers lock where the file system
  // can, and so does a program that changes an existing file (briefly, e.g. to replace a group).
  const bool locks = mode == Mode::read_only || mode == Mode::read_write;
  check(H5Pset_file_locking(fapl.get(), locks, 1), "", "cannot set file locking");
  // Closing the file closes everything still open in it, so close() really releases the file.
  check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "", "cannot set close degree");
  hid_t id = H5I_INVALID_HID;
  switch (mode) {
    case Mode::create_exclusive:
      id = H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.get());
      break;
    case Mode::create_truncate:
      id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
      break;
    case Mode::read_only:
      id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get());
      break;
    case Mode::read_write:
      id = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get());
      break;
    case Mode::create_in_memory:
      check(H5Pset_fapl_core(fapl.get(), 1 << 20, /*backing_store=*/0), "", "cannot select the memory driver");
      id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
      break;
  }
  const bool opens = mode == Mode::read_only || mode == Mode::read_write;
  id_ = Id(check(id, "", opens ? "cannot open HDF5 file" : "cannot create HDF5 file"), H5Fclose);
}

void File::flush() {
  check(H5Fflush(id(), H5F_SCOPE_LOCAL), "", "cannot flush");
}

void File::close() {
  check(id_.close(), "", "cannot close");
}

std::vector<char> File::image() {
  flush();
  const ssize_t size = check(H5Fget_file_image(id(), nullptr, 0), "", "cannot get the file image");
  std::vector<char> bytes(static_cast<std::size_t>(size));
  check(H5Fget_file_image(id(), bytes.data(), bytes.size()), "", "cannot get the file image");
  return bytes;
}

hsize_t File::element_count(const Shape& shape) {
  hsize_t count = 1;
  for (hsize_t extent : shape) count *= extent;
  return count;
}

bool File::exists(const std::string& name) const {
  // H5Lexists needs every group on the path to exist, so test the path one component at a time.
  for (std::size_t end = name.find('/', 1);; end = name.find('/', end + 1)) {
    const std::string prefix = name.substr(0, end);
    if (prefix.size() > 1 && check(H5Lexists(id(), prefix.c_str(), H5P_DEFAULT), name, "cannot look up") <= 0)
      return false;
    if (end == std::string::npos) return true;
  }
}

void File::create_group(const std::string& name) {
  const Id lcpl = link_creation_properties(path_, name);
  Id group(check(H5Gcreate2(id(), name.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), name, "cannot create group"),
           H5Gclose);
}

void File::remove(const std::string& name) {
  check(H5Ldelete(id(), name.c_str(), H5P_DEFAULT), name, "cannot remove");
}

void File::move(const std::string& from, const std::string& to) {
  const Id lcpl = link_creation_properties(path_, to);
  check(H5Lmove(id(), from.c_str(), id(), to.c_str(), lcpl.get(), H5P_DEFAULT), from, "cannot rename to " + to);
}

std::vector<std::string> File::member_names(const std::string& group) const {
  Id id_of_group(check(H5Gopen2(id(), group.c_str(), H5P_DEFAULT), group, "cannot open group"), H5Gclose);
  H5G_info_t info;
  check(H5Gget_info(id_of_group.get(), &info), group, "cannot list group");
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const auto length =
        check(H5Lget_name_by_idx(id_of_group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT), group,
              "cannot list group");
    std::string name(std::size_t(length) + 1, '\0');
    check(H5Lget_name_by_idx(id_of_group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(),
                             H5P_DEFAULT),
          group, "cannot list group");
    name.resize(std::size_t(length));
    names.push_back(name);
  }
  return names;
}

Shape File::shape(const std::string& dataset) const {
  Id set(check(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), dataset, "cannot open dataset"), H5Dclose);
  Id space(check(H5Dget_space(set.get()), dataset, "cannot get dataspace"), H5Sclose);
  const int rank = int(check(H5Sget_simple_extent_ndims(space.get()), dataset, "cannot get rank"));
  Shape dims(rank);
  check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), dataset, "cannot get shape");
  return dims;
}

void File::create_row_view(const std::string& view, const std::string& source, hsize_t row, const Shape& view_shape) {
  Id set(check(H5Dopen2(id(), source.c_str(), H5P_DEFAULT), source, "cannot open dataset"), H5Dclose);
  Id type(check(H5Dget_type(set.get()), source, "cannot get type"), H5Tclose);
  Id source_space(check(H5Dget_space(set.get()), source, "cannot get dataspace"), H5Sclose);
  const Shape rows = shape(source);
  if (rows.empty() || row >= rows[0]) fail(source, "row " + std::to_string(row) + " out of range for the view " + view);
  Shape start(rows.size(), 0), count = rows;
  start[0] = row;
  count[0] = 1;
  check(H5Sselect_hyperslab(source_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), source,
        "cannot select a row");
  if (element_count(view_shape) != element_count(count))
    fail(view, "a view must have as many elements as a row of " + source);
  const Id view_space = simple_space(view_shape, path_, view);
  Id dcpl(check(H5Pcreate(H5P_DATASET_CREATE), view, "cannot create dataset properties"), H5Pclose);
  check(H5Pset_virtual(dcpl.get(), view_space.get(), ".", source.c_str(), source_space.get()), view,
        "cannot map the view onto " + source);
  const Id lcpl = link_creation_properties(path_, view);
  Id created(check(H5Dcreate2(id(), view.c_str(), type.get(), view_space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
                   view, "cannot create the view"),
             H5Dclose);
  check(created.close(), view, "cannot close the view");
}

void File::write_raw(const std::string& dataset, hid_t memory_type, hid_t file_type, const void* values,
                     const Shape& shape) {
  const Id space = simple_space(shape, path_, dataset);
  const Id lcpl = link_creation_properties(path_, dataset);
  Id set(check(H5Dcreate2(id(), dataset.c_str(), file_type, space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), dataset,
               "cannot create dataset"),
         H5Dclose);
  if (element_count(shape) > 0)
    check(H5Dwrite(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), dataset, "cannot write");
  check(set.close(), dataset, "cannot close dataset");
}

namespace {

/// Compact or contiguous data: stored in full (`bytes` of it), within the file's size.
void require_stored_whole(const File& file, hid_t set, const std::string& dataset, hsize_t bytes) {
  hsize_t file_bytes = 0;
  file.check(H5Fget_filesize(file.id(), &file_bytes), dataset, "cannot get the file size");
  const hsize_t stored = H5Dget_storage_size(set);
  if (stored < bytes || bytes > file_bytes)
    file.fail(dataset, "the file does not hold its values (" + std::to_string(stored) + " bytes stored of " +
                           std::to_string(bytes) + ", in a file of " + std::to_string(file_bytes) + ")");
}

/// Chunked data: every chunk of the selection (`start`, `count`) stored. Each lookup that
/// succeeds is another stored chunk, so the walk ends within the chunks the file holds; they are
/// counted (a pass over the chunk index) only for the message of a selection that needs more.
void require_chunks_stored(const File& file, hid_t set, hid_t properties, const std::string& dataset,
                           const Shape& start, const Shape& count) {
  const std::size_t rank = start.size();
  Shape chunk(rank);
  if (H5Pget_chunk(properties, int(rank), chunk.data()) != int(rank) ||
      std::find(chunk.begin(), chunk.end(), hsize_t(0)) != chunk.end())
    file.fail(dataset, "cannot get its chunks");
  Shape first(rank), last(rank);
  std::optional<hsize_t> touched = 1;
  for (std::size_t d = 0; d < rank; ++d) {
    first[d] = start[d] / chunk[d];
    last[d] = (start[d] + count[d] - 1) / chunk[d];
    if (touched) touched = product(*touched, last[d] - first[d] + 1);
  }
  const auto refuse_missing_chunks = [&] {  // always throws
    Id space(file.check(H5Dget_space(set), dataset, "cannot get dataspace"), H5Sclose);
    hsize_t stored = 0;
    file.check(H5Dget_num_chunks(set, space.get(), &stored), dataset, "cannot count its chunks");
    if (!touched || *touched > stored)
      file.fail(dataset, "the file does not hold its values (" +
                             (touched ? std::to_string(*touched) : std::string("too many")) + " chunks needed, " +
                             std::to_string(stored) + " stored)");
    file.fail(dataset, "the file does not hold its values (a chunk it needs was never written)");
  };
  if (!touched) refuse_missing_chunks();
  Shape index = first, offset(rank);
  for (hsize_t k = 0; k < *touched; ++k) {
    for (std::size_t d = 0; d < rank; ++d) offset[d] = index[d] * chunk[d];
    unsigned filters = 0;
    haddr_t address = HADDR_UNDEF;
    hsize_t size = 0;
    if (H5Dget_chunk_info_by_coord(set, offset.data(), &filters, &address, &size) < 0 || address == HADDR_UNDEF)
      refuse_missing_chunks();
    for (std::size_t d = rank; d-- > 0;) {  // the next chunk, last dimension fastest
      if (++index[d] <= last[d]) break;
      index[d] = first[d];
    }
  }
}

}  // namespace

void File::require_stored(const std::string& dataset, hsize_t first_row, hsize_t row_count) const {
  const Shape dims = shape(dataset);
  Shape start(dims.size(), 0), count = dims;  // the selection: its rows, or everything of a scalar
  if (!dims.empty()) start[0] = first_row, count[0] = row_count;
  Id set(check(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), dataset, "cannot open dataset"), H5Dclose);
  Id type(check(H5Dget_type(set.get()), dataset, "cannot get type"), H5Tclose);
  Id properties(check(H5Dget_create_plist(set.get()), dataset, "cannot get its layout"), H5Pclose);
  std::optional<hsize_t> bytes = H5Tget_size(type.get()), all_bytes = bytes;
  for (std::size_t d = 0; d < dims.size(); ++d) {
    if (bytes) bytes = product(*bytes, count[d]);
    if (all_bytes) all_bytes = product(*all_bytes, dims[d]);
  }
  if (!bytes || !all_bytes) fail(dataset, "its shape holds more values than can be counted");
  if (*bytes == 0) return;
  switch (H5Pget_layout(properties.get())) {
    case H5D_COMPACT:
    case H5D_CONTIGUOUS:
      return require_stored_whole(*this, set.get(), dataset, *all_bytes);
    case H5D_CHUNKED:
      return require_chunks_stored(*this, set.get(), properties.get(), dataset, start, count);
    default:
      fail(dataset, "is not stored in this file (a virtual dataset?)");
  }
}

void File::read_raw(const std::string& dataset, hid_t memory_type, void* values, std::size_t count) const {
  Id set(check(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), dataset, "cannot open dataset"), H5Dclose);
  if (count > 0) check(H5Dread(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), dataset, "cannot read");
}

void File::read_rows_raw(const std::string& dataset, hid_t memory_type, hsize_t first_row, hsize_t row_count,
                         void* values) const {
  Shape count = shape(dataset);
  if (count.empty() || first_row + row_count > count[0])
    fail(dataset, "rows " + std::to_string(first_row) + ".." + std::to_string(first_row + row_count) +
                      " out of range (it has " + std::to_string(count.empty() ? 0 : count[0]) + ")");
  require_stored(dataset, first_row, row_count);
  count[0] = row_count;
  Shape start(count.size(), 0);
  start[0] = first_row;
  Id set(check(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), dataset, "cannot open dataset"), H5Dclose);
  Id file_space(check(H5Dget_space(set.get()), dataset, "cannot get dataspace"), H5Sclose);
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), dataset,
        "cannot select rows");
  const Id memory_space = simple_space(count, path_, dataset);
  if (element_count(count) > 0)
    check(H5Dread(set.get(), memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, values), dataset,
          "cannot read rows");
}

Id File::new_attribute(const std::string& owner, const std::string& name, hid_t type, hid_t space) {
  const std::string object = owner + " attribute " + name;
  if (has_attribute(owner, name))
    check(H5Adelete_by_name(id(), owner.c_str(), name.c_str(), H5P_DEFAULT), object, "cannot replace");
  return Id(
      check(H5Acreate_by_name(id(), owner.c_str(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
            object, "cannot create attribute"),
      H5Aclose);
}

Id File::open_attribute(const std::string& owner, const std::string& name) const {
  return Id(check(H5Aopen_by_name(id(), owner.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                  owner + " attribute " + name, "cannot open attribute"),
            H5Aclose);
}

void File::set_attribute(const std::string& owner, const std::string& name, const std::string& value) {
  const std::string object = owner + " attribute " + name;
  const Id type = variable_string_type(path_, object);
  const Id space = simple_space({}, path_, object);
  Id attribute = new_attribute(owner, name, type.get(), space.get());
  const char* text = value.c_str();
  check(H5Awrite(attribute.get(), type.get(), &text), object, "cannot write attribute");
}

void File::set_attribute(const std::string& owner, const std::string& name, const std::vector<std::string>& values) {
  const std::string object = owner + " attribute " + name;
  const Id type = variable_string_type(path_, object);
  const Id space = simple_space({hsize_t(values.size())}, path_, object);
  Id attribute = new_attribute(owner, name, type.get(), space.get());
  std::vector<const char*> texts;
  for (const auto& value : values) texts.push_back(value.c_str());
  if (!texts.empty()) check(H5Awrite(attribute.get(), type.get(), texts.data()), object, "cannot write attribute");
}

void File::set_attribute_raw(const std::string& owner, const std::string& name, hid_t memory_type, hid_t file_type,
                             const void* values, std::size_t count) {
  const std::string object = owner + " attribute " + name;
  const Id space = simple_space(count == 1 ? Shape{} : Shape{hsize_t(count)}, path_, object);
  Id attribute = new_attribute(owner, name, file_type, space.get());
  if (count > 0) check(H5Awrite(attribute.get(), memory_type, values), object, "cannot write attribute");
}

bool File::has_attribute(const std::string& owner, const std::string& name) const {
  return check(H5Aexists_by_name(id(), owner.c_str(), name.c_str(), H5P_DEFAULT), owner + " attribute " + name,
               "cannot look up") > 0;
}

std::size_t File::attribute_size(const std::string& owner, const std::string& name) const {
  const Id attribute = open_attribute(owner, name);
  Id space(check(H5Aget_space(attribute.get()), owner + " attribute " + name, "cannot get dataspace"), H5Sclose);
  return std::size_t(check(H5Sget_simple_extent_npoints(space.get()), owner + " attribute " + name, "cannot count"));
}

void File::read_attribute_raw(const std::string& owner, const std::string& name, hid_t memory_type,
                              void* values) const {
  const Id attribute = open_attribute(owner, name);
  check(H5Aread(attribute.get(), memory_type, values), owner + " attribute " + name, "cannot read attribute");
}

std::string File::string_attribute(const std::string& owner, const std::string& name) const {
  const std::string object = owner + " attribute " + name;
  if (attribute_size(owner, name) != 1) fail(object, "expected one string");
  const Id attribute = open_attribute(owner, name);
  const Id stored(check(H5Aget_type(attribute.get()), object, "cannot get type"), H5Tclose);
  if (H5Tget_class(stored.get()) != H5T_STRING) fail(object, "is not a string");
  // Read through the stored type's own character set and padding: HDF5 does not convert those.
  const Id memory(check(H5Tget_native_type(stored.get(), H5T_DIR_ASCEND), object, "cannot get type"), H5Tclose);
  if (check(H5Tis_variable_str(stored.get()), object, "cannot get type") > 0) {
    char* text = nullptr;
    check(H5Aread(attribute.get(), memory.get(), &text), object, "cannot read attribute");
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
  }
  std::string value(H5Tget_size(stored.get()), '\0');
  check(H5Aread(attribute.get(), memory.get(), value.data()), object, "cannot read attribute");
  return value.substr(0, value.find('\0'));
}

ExtendibleDataset::ExtendibleDataset(File& file, const std::string& name, hid_t memory_type, hid_t file_type,
                                     const Shape& row_shape)
    : file_path_(file.path()), name_(name), memory_type_(memory_type), row_shape_(row_shape) {
  Shape dims{0}, max_dims{H5S_UNLIMITED}, chunk{chunk_rows(file_type, row_shape)};
  for (hsize_t extent : row_shape) {
    dims.push_back(extent);
    max_dims.push_back(extent);
    chunk.push_back(std::max<hsize_t>(extent, 1));
  }
  Id space(check(H5Screate_simple(int(dims.size()), dims.data(), max_dims.data()), file_path_, name,
                 "cannot create dataspace"),
           H5Sclose);
  Id dcpl(check(H5Pcreate(H5P_DATASET_CREATE), file_path_, name, "cannot create dataset properties"), H5Pclose);
  check(H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data()), file_path_, name, "cannot set chunking");
  const Id lcpl = link_creation_properties(file_path_, name);
  dataset_ = Id(check(H5Dcreate2(file.id(), name.c_str(), file_type, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
                      file_path_, name, "cannot create dataset"),
                H5Dclose);
}

void ExtendibleDataset::append(const void* values, hsize_t row_count) {
  Shape dims{rows_ + row_count}, start{rows_}, count{row_count};
  for (hsize_t extent : row_shape_) {
    dims.push_back(extent);
    start.push_back(0);
    count.push_back(extent);
  }
  check(H5Dset_extent(dataset_.get(), dims.data()), file_path_, name_, "cannot extend");
  Id file_space(check(H5Dget_space(dataset_.get()), file_path_, name_, "cannot get dataspace"), H5Sclose);
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), file_path_,
        name_, "cannot select rows");
  Id memory_space(
      check(H5Screate_simple(int(count.size()), count.data(), nullptr), file_path_, name_, "cannot create dataspace"),
      H5Sclose);
  if (File::element_count(count) > 0)
    check(H5Dwrite(dataset_.get(), memory_type_, memory_space.get(), file_space.get(), H5P_DEFAULT, values), file_path_,
          name_, "cannot append");
  rows_ += row_count;
}

}  // namespace grt::h5
