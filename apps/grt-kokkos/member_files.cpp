#include "apps/grt-kokkos/member_files.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "apps/grt-kokkos/csv_text.hpp"
#include "solver/io/file_io.hpp"

namespace grt {
namespace {

namespace fs = std::filesystem;

/// `text` on one line: a record holds one value per line.
std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

double number_of(const std::map<std::string, std::string>& values, const std::string& key, const std::string& path) {
  const auto found = values.find(key);
  if (found == values.end()) throw FileError(path + ": no " + key + " in this member record");
  try {
    return std::stod(found->second);
  } catch (const std::exception&) {
    throw FileError(path + ": " + key + " = " + found->second + " is not a number");
  }
}

/// number_of, which must be an int: casting another double to int is undefined.
int integer_of(const std::map<std::string, std::string>& values, const std::string& key, const std::string& path) {
  const double value = number_of(values, key, path);
  if (!(value >= std::numeric_limits<int>::min() && value <= std::numeric_limits<int>::max()) ||
      value != std::floor(value))
    throw FileError(path + ": " + key + " = " + values.at(key) + " is not an integer");
  return int(value);
}

}  // namespace

std::string MemberFiles::stem(int part) const {
  return (fs::path(directory_) / (part == 0 ? name_ : name_ + "-resume" + std::to_string(part))).string();
}

std::string MemberFiles::output(int part) const {
  return stem(part) + ".h5";
}

std::string MemberFiles::checkpoint(int part) const {
  return stem(part) + ".ckpt";
}

std::string MemberFiles::record() const {
  return (fs::path(directory_) / (name_ + ".member")).string();
}

int MemberFiles::parts() const {
  int part = 0;
  while (fs::exists(output(part))) ++part;
  return part;
}

int MemberFiles::last_checkpointed_part() const {
  int last = -1;
  for (int part = 0; part < parts(); ++part)
    if (fs::exists(checkpoint(part))) last = part;
  return last;
}

void MemberFiles::remove_parts_from(int first_part) const {
  for (int part = first_part; fs::exists(output(part)); ++part) {
    remove_file_quietly(output(part));
    remove_file_quietly(stem(part) + ".xmf");
    remove_file_quietly(checkpoint(part));
  }
}

void write_member_record(const std::string& path, const MemberRecord& r) {
  const std::string text = std::string("status = ") + (r.ok ? "ok" : "failed") +
                           "\nexit_code = " + std::to_string(r.exit_code) + "\nend_time_s = " + exact(r.end_time_s) +
                           "\nwall_time_s = " + exact(r.wall_time_s) + "\nrank = " + std::to_string(r.rank) +
                           "\nerror = " + one_line(r.error) + "\n";
  write_file_atomically(path, text.data(), text.size(), Durability::atomic_only);
}

std::optional<MemberRecord> read_member_record(const std::string& path) {
  if (!fs::exists(path)) return std::nullopt;
  std::ifstream in(path);
  if (!in) throw FileError(path + ": cannot read this member record");
  std::map<std::string, std::string> values;
  for (std::string line; std::getline(in, line);) {
    const std::size_t equals = line.find(" = ");
    if (equals != std::string::npos) values[line.substr(0, equals)] = line.substr(equals + 3);
  }
  MemberRecord r;
  r.ok = values["status"] == "ok";
  r.exit_code = integer_of(values, "exit_code", path);
  r.end_time_s = number_of(values, "end_time_s", path);
  r.wall_time_s = number_of(values, "wall_time_s", path);
  r.rank = integer_of(values, "rank", path);
  r.error = values["error"];
  return r;
}

}  // namespace grt
