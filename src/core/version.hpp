// The tool's version, as --version, results.json, the dossiers' metadata and the shard records
// print it: the project's version (CMakeLists.txt) and, for a build from a git checkout, the
// commit it was built from, "0.5.0+git.1a2b3c4d5e6f" (".dirty" when tracked files differed).
// Written at build time by cmake/version.cmake into a file of its own, so that a new commit
// recompiles that file only.
#pragma once

#include <string>

namespace hstcad {

/// The version string, e.g. "0.5.0+git.1a2b3c4d5e6f".
const char* version();

/// "hstcad <version>": how --version, the records and the batch's fingerprint name the tool.
inline std::string tool_and_version() {
  return std::string("hstcad ") + version();
}

}  // namespace hstcad
