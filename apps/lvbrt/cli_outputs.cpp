#include "cli_outputs.h"

#include <system_error>

#include "cli_common.h"

namespace lvbrt::cli {
namespace {

// Names that resolve to one file (a.png, ./a.png, a link to it) share an identity.
std::string identity_of(const std::filesystem::path& path) {
  if (path == OutputFile::kStdout) return std::string(OutputFile::kStdout);
  std::error_code ec;
  const std::filesystem::path full = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return ec ? std::filesystem::absolute(path).lexically_normal().string() : full.string();
}

}  // namespace

OutputFile& Outputs::add(const std::string& option, const std::filesystem::path& path) {
  // Outputs sharing a device (-o /dev/null --json /dev/null) do not overwrite each other.
  std::error_code ec;
  const bool device = std::filesystem::is_character_file(path, ec);
  const std::string identity = device ? std::string() : identity_of(path);
  for (const Entry& e : entries_)
    if (!identity.empty() && e.identity == identity)
      throw UsageError(option + ": '" + path.string() + "' is also the output of " + e.option +
                       (identity == OutputFile::kStdout ? " (only one output can go to standard output)" : ""));
  try {
    entries_.push_back({option, identity, std::make_unique<OutputFile>(path)});
  } catch (const OutputError& e) {
    throw UsageError(option + ": " + e.what());
  }
  return *entries_.back().file;
}

void Outputs::commit_all() {
  for (Entry& e : entries_) e.file->commit();
}

void write_stdout(std::string_view text) {
  OutputFile out(std::string(OutputFile::kStdout));
  out.write(text);
  out.commit();
}

bool Outputs::uses_stdout() const {
  for (const Entry& e : entries_)
    if (e.file->is_stdout()) return true;
  return false;
}

}  // namespace lvbrt::cli
