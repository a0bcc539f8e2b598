#pragma once
// Writes a whole file so that a reader never sees half of it: a temporary file next to the target,
// then rename. Throws std::runtime_error naming the path on an I/O failure.
#include <string>

namespace asc_fish {

void writeFileAtomically(const std::string& path, const std::string& content);

}  // namespace asc_fish
