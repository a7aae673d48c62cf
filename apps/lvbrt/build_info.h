#pragma once
// What a binary is and where it runs: the version and git commit it was built from, the
// compiler and the libraries it runs with, and the machine, for --version and for the
// provenance every JSON output carries.

#include <string>

#include <nlohmann/json.hpp>

namespace lvbrt::cli {

/// "0949ff1a2b3c" (12 hex digits), with "-dirty" when tracked files differed from the commit
/// at build time; "unknown" without git.
const char* git_commit();

/// "g++ 12.2.0" or "clang 14.0.6".
std::string compiler_text();

/// The text of `lvbrt --version`: version and commit on the first line, then the compiler,
/// Embree and oneTBB versions.
std::string version_text();

/// The first two members of every JSON document lvbrt writes: "schema" {"name", "version"}
/// (the version rises when a member changes meaning or disappears; added members keep it)
/// and "lvbrt" {"version", "commit"}.
nlohmann::json json_document(const std::string& schema, int schema_version);

/// The machine and build a benchmark ran on: CPU model, logical CPUs (and those this process
/// may use), compiler, Embree and oneTBB versions.
nlohmann::json host_json();

}  // namespace lvbrt::cli
