#include "common/text_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "common/load_error.h"

namespace esplab {

std::string readTextFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_directory(status)) throw LoadError(path, "", "is a directory, expected a file");
  if (fs::is_regular_file(status)) {
    const auto size = fs::file_size(path, ec);
    if (!ec && size > kMaxInputFileBytes)
      throw LoadError(path, "", "file is larger than " +
                                    std::to_string(kMaxInputFileBytes >> 20) + " MB (" +
                                    std::to_string(size >> 20) + " MB)");
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw LoadError(path, "", std::string("cannot open file") +
                                  (err != 0 ? std::string(": ") + std::strerror(err) : ""));
  }
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    // Also bounds what is not a regular file (a pipe, a character device).
    if (text.size() > kMaxInputFileBytes)
      throw LoadError(path, "", "file is larger than " +
                                    std::to_string(kMaxInputFileBytes >> 20) + " MB");
  }
  if (in.bad()) throw LoadError(path, "", "read error");
  return text;
}

std::string_view stripUtf8Bom(std::string_view text) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (text.substr(0, kBom.size()) == kBom) text.remove_prefix(kBom.size());
  return text;
}

std::string quoteForError(std::string_view value, std::size_t max_chars) {
  if (value.size() <= max_chars) return "'" + std::string(value) + "'";
  return "'" + std::string(value.substr(0, max_chars)) + "…' (" + std::to_string(value.size()) +
         " bytes)";
}

}  // namespace esplab
