#pragma once
// Writing results: every file appears atomically (written to a temporary name in the same
// folder, then renamed), so an interrupted run never leaves a truncated file.
#include <string>

namespace game {

// Throws std::runtime_error naming the file when it cannot be written.
void writeFileAtomic(const std::string& path, const std::string& contents);

}  // namespace game
