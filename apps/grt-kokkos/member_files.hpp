#pragma once
// A member's files in the ensemble directory (docs/output-format.md, "The ensemble directory"):
// its output <name>.h5 with the sidecar, checkpoint and packing a run writes beside it; the
// continuations of an interrupted run, <name>-resume<k>.h5, each continued from the checkpoint
// of the part before; and its record <name>.member, written when a run of it has ended, which
// says how.

#include <optional>
#include <string>

namespace grt {

class MemberFiles {
 public:
  MemberFiles(std::string directory, std::string name) : directory_(std::move(directory)), name_(std::move(name)) {}

  /// Part 0: <name>.h5, the member's run; part k > 0: <name>-resume<k>.h5.
  std::string output(int part) const;
  /// The checkpoint a run writes beside output(part).
  std::string checkpoint(int part) const;
  std::string record() const;
  /// How many parts there are: output(0) .. output(parts() − 1) all exist.
  int parts() const;
  /// The last part whose checkpoint exists, or -1 if none does: where an interrupted run goes on.
  int last_checkpointed_part() const;
  /// Removes output(k) for k ≥ first_part with their sidecars and checkpoints (a run started
  /// afresh makes the old continuations stale).
  void remove_parts_from(int first_part) const;

 private:
  std::string stem(int part) const;

  std::string directory_;
  std::string name_;
};

/// How a member's last run ended, as its record file keeps it.
struct MemberRecord {
  bool ok = false;
  int exit_code = -1;        ///< RunExit of the run
  double end_time_s = 0.0;   ///< simulated time the member reached (ok), or its scene's end time
  double wall_time_s = 0.0;  ///< of that run
  int rank = 0;              ///< that ran it
  std::string error;         ///< why it failed; one line
};

/// Writes the record atomically: lines "key = value" (docs/output-format.md).
void write_member_record(const std::string& path, const MemberRecord& record);
/// The record in `path`; none if there is no file. Throws FileError for a file it cannot read.
std::optional<MemberRecord> read_member_record(const std::string& path);

}  // namespace grt
