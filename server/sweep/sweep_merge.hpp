#pragma once
/// Merging sweep databases (the shards of `octosim sweep run --shard i/N`, whole sweeps, earlier
/// merges) into one: every flight of every input, identified by (case, controller), goes once
/// into the output's sweep of the same spec (shard 0 of 1), with the runs of its kept telemetry.
/// Merging again, or merging overlapping inputs, changes nothing. Inputs of different specs are
/// refused before anything is written.
///
/// Times. The merged sweep's started_at and finished_at span the flights it holds: the earliest
/// start and the latest finish of the input sweeps that brought it flights (with the merged
/// sweep's own, when it had some already), so its elapsed time and rate are those of the flying,
/// not of the merging: shards flown side by side give the wall time of the whole, shards flown
/// one after the other include the time between them. A merge that adds no flight changes
/// neither its times nor its status. An input sweep that never finished (its process was killed)
/// counts with its start only; when no input that brought flights has a finish, the merge's time
/// stands for it.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "store/database.hpp"
#include "sweep/sweep_repository.hpp"

namespace octosim::sweep {

/// Inputs (or the output) hold sweeps of different specs.
class SpecMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One sweep found in an input file.
struct MergeSource {
  std::filesystem::path path;
  std::string sweep_id;
  std::string spec_hash;
  int shard_index = 0;
  int shard_count = 1;
  std::int64_t flights = 0;
  std::optional<double> started_at, finished_at;
  std::int64_t flights_added = 0;  // new in the output
};

struct MergeResult {
  std::string sweep_id;  // in the output
  std::string spec_hash;
  std::vector<MergeSource> sources;
  std::int64_t flights_added = 0;     // new in the output
  std::int64_t flights_recorded = 0;  // in the output afterwards
  std::int64_t n_cases = 0, n_flights = 0;
  std::vector<std::int64_t> missing_cases;  // cases some controller's flight is missing for
  std::vector<int> shard_counts;            // of the sources, distinct, ascending
};

/// The sweep databases in `dir` (sweep.db and shard-*-of-*.db, by name), or `dir` itself when
/// it is a file.
std::vector<std::filesystem::path> sweep_files(const std::filesystem::path& dir);

struct MergeOptions {
  std::string version;  // the build, recorded with a sweep the merge creates
  std::string git_commit;
  /// The output holds this spec's sweep only (a sweep folder's sweep.db): a sweep of another
  /// spec there is a SpecMismatch. False for a server's database, which holds many.
  bool single_spec_output = true;
};

/// Merges every sweep of every input into `out` (opened by store::Database::open, so migrated;
/// no transaction open: inputs are ATTACHed), skipping an input that is `out`'s own file.
/// Throws SpecMismatch naming both spec hashes and their files, std::invalid_argument when no
/// input holds a sweep, store::StoreError on I/O.
MergeResult merge_sweeps(store::Database& out, const std::vector<std::filesystem::path>& inputs,
                         const MergeOptions& options);

/// merge_sweeps into the database file `out_path` (its folder created if missing), leaving
/// nothing behind when it throws: a new file is written under a temporary name beside it and
/// renamed once the merge is done (a folder it created is removed again); an existing file is
/// written only after every input has been checked against it.
MergeResult merge_into_file(const std::filesystem::path& out_path,
                            const std::vector<std::filesystem::path>& inputs, const MergeOptions& options,
                            const std::filesystem::path& migrations_dir);

}  // namespace octosim::sweep
