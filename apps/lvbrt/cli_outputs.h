#pragma once
// The files a subcommand writes. Each is declared with the option that names it before any
// work starts, so that a bad path fails in a second rather than after a long render, and is
// written through an OutputFile (base/output_file.h): a temporary file beside the target,
// renamed into place only when complete, removed on failure or interrupt.
//
// Rules for every output of every subcommand (docs/DECISIONS.md, "Command line"):
//  * "-" is standard output; the subcommand's text report then goes to stderr (report()).
//  * A missing folder is an error naming the path; folders are never created.
//  * Two options naming the same file (or both "-") are an error; a device (/dev/null) may
//    take several.
//  * Creating the output fails with exit status 2 (a bad option); a write failing later
//    (disk full) with exit status 1, naming the file.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "lvbrt/base/output_file.h"

namespace lvbrt::cli {

class Outputs {
 public:
  /// Declares the output `path` of `option` (e.g. "-o", "--json") and creates its temporary
  /// file. Throws UsageError naming the option and the path when it cannot be written or
  /// another option already names it.
  OutputFile& add(const std::string& option, const std::filesystem::path& path);

  /// Commits every output, in the order declared.
  void commit_all();

  /// Whether an output goes to standard output.
  bool uses_stdout() const;

  /// Where text reports go: stdout, or stderr when stdout carries an output.
  std::FILE* report() const { return uses_stdout() ? stderr : stdout; }

 private:
  struct Entry {
    std::string option;
    std::string identity;  // what makes two names the same file
    std::unique_ptr<OutputFile> file;
  };
  std::vector<Entry> entries_;
};

/// Writes a subcommand's result (its JSON, a report) to standard output through an
/// OutputFile, so that a failed write is an error naming its reason (text printed with
/// printf is checked at exit, by run_main).
void write_stdout(std::string_view text);

}  // namespace lvbrt::cli
