#pragma once
// Host-side file plumbing shared by the output, XDMF and checkpoint files: one exception type
// for every file failure, a non-owning view of a host array, and writing a file atomically.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace grt {

/// A file could not be created, written, read or renamed. The message names the file and, where
/// there is one, the dataset or attribute, and says what went wrong.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A contiguous host array that the file layer reads but does not own: a std::vector, or the
/// data() and size() of a host mirror of a Kokkos View. Keeps this layer free of Kokkos; the
/// array must outlive the call it is passed to.
template <class T>
struct ArrayRef {
  const T* data = nullptr;
  std::size_t size = 0;

  ArrayRef() = default;
  ArrayRef(const T* pointer, std::size_t count) : data(pointer), size(count) {}
  ArrayRef(const std::vector<T>& values) : data(values.data()), size(values.size()) {}  // NOLINT: implicit on purpose
};

/// Whether write_file_atomically() makes the new content durable before returning (fsync of the
/// file and of its directory: it survives a crash of the machine) or only atomic (readers see
/// the old or the new content, never a mix).
enum class Durability { atomic_only, synced };

/// Writes `size` bytes to `path` + ".tmp", then renames that over `path` in one step. On
/// failure removes the temporary file, leaves `path` as it was and throws FileError (with errno's
/// reason, e.g. "No space left on device").
void write_file_atomically(const std::string& path, const void* bytes, std::size_t size, Durability durability);

/// Throws FileError naming `path` unless a file can be created there: its directory exists and
/// takes a new file (checked by creating and removing an empty probe file beside it, so a
/// read-only file system or a missing permission are found too), `path` is not a directory, and,
/// unless `overwrite`, `path` does not exist. Writes no data: for checking every path a run
/// will write before it does any work.
void check_can_create(const std::string& path, bool overwrite);

/// Removes a file if it exists, ignoring every error (for clean-up paths that already throw).
void remove_file_quietly(const std::string& path) noexcept;

}  // namespace grt
