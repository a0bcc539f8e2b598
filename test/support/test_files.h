#pragma once
// Files in tests: a fresh folder under the temporary directory, and a file's bytes.
#include <string>

namespace asc_fish {

// <tmp>/<name>, emptied (removed if it exists; the code under test creates it).
std::string freshTestDir(const std::string& name);
// The whole file ("" when it cannot be read).
std::string slurp(const std::string& path);

}  // namespace asc_fish
