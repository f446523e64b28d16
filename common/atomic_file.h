#pragma once
// Writing results: every file appears atomically (written to a temporary name in the same
// folder, then renamed), so an interrupted run never leaves a truncated file, and a failed
// write (a full disk) leaves neither a truncated file nor its temporary.
#include <stdexcept>
#include <string>

namespace esplab {

// A result file that could not be written; what() names the file and the system's reason
// ("No space left on device"). The CLI exits 2 on it: the output place is unusable.
class WriteError : public std::runtime_error {
 public:
  WriteError(const std::string& path, const std::string& reason, int error_number = 0);
  const std::string& path() const { return path_; }
  int errorNumber() const { return errno_; }  // errno of the failing call; 0 if none
  // The file system is full or the process's file-size limit is reached: nothing more can be
  // written there until space is freed, so a batch should stop taking new runs.
  bool outOfSpace() const;

 private:
  std::string path_;
  int errno_;
};

// Throws WriteError naming the file when it cannot be written; the temporary is removed.
void writeFileAtomic(const std::string& path, const std::string& contents);

// For writers that produce a file themselves (MATLAB, PLplot): the temporary name beside
// `path` to write to, and the rename that puts it in place (removes it and throws WriteError
// on failure).
std::string temporaryPathFor(const std::string& path);
void commitTemporary(const std::string& tmp, const std::string& path);

}  // namespace esplab
