#pragma once
// Output files that are never left half-written. The bytes go to a temporary file beside the
// target (same folder, so the final rename is atomic); every write is checked, and so are the
// final flush, fsync and close; only a complete file is renamed over the target, so an
// existing file stays untouched until the new one is whole. "-" means standard output, and an
// existing target that is not a regular file (/dev/null, a FIFO) is written in place.
//
// Every output of the CLI goes through this class (apps/lvbrt/cli_outputs.h declares them
// before the work starts). Uncommitted temporary files are registered, so that an interrupt
// handler can remove them (abandon_all_outputs()).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace lvbrt {

/// An output that could not be created or written; what() is "cannot write 'PATH': REASON"
/// ("cannot write to standard output: REASON" for "-").
class OutputError : public std::runtime_error {
 public:
  OutputError(std::string path, const std::string& reason);
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

class OutputFile {
 public:
  /// The name that selects standard output.
  static constexpr std::string_view kStdout = "-";

  /// Creates the temporary file beside `path` now, so that a missing folder, a directory in the
  /// way or a folder without write permission fails before any work (OutputError). Missing
  /// folders are never created.
  explicit OutputFile(const std::filesystem::path& path);
  /// Removes the temporary file unless commit() succeeded.
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// The target as given.
  const std::filesystem::path& path() const { return path_; }
  bool is_stdout() const;

  /// Appends bytes (buffered); throws OutputError at the first failed write.
  void write(std::string_view bytes);
  void write(std::span<const std::uint8_t> bytes);
  /// A stream over the same buffer, for writers that take std::ostream. A failed write sets
  /// its badbit; commit() reports it.
  std::ostream& stream();

  /// Flushes, fsyncs and closes the file and renames it over the target. Throws OutputError
  /// (and removes the temporary file) if any step fails. Call once.
  void commit();

 private:
  class Sink;
  std::filesystem::path path_;
  std::unique_ptr<Sink> sink_;
  std::unique_ptr<std::ostream> stream_;
};

/// Writes `bytes` to `path` through an OutputFile (create, write, commit).
void write_output_file(const std::filesystem::path& path, std::string_view bytes);
void write_output_file(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);

/// For an interrupt handler that is about to end the process: removes the temporary file of
/// every uncommitted OutputFile and keeps the registry locked, so that no commit can rename a
/// file afterwards. Returns how many files it removed. Never returns to normal operation.
int abandon_all_outputs();

}  // namespace lvbrt
