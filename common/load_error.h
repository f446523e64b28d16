#pragma once
// An error found while loading a user file: it names the file, the key path (or line) and the
// problem, so the CLI can print it and exit with code 2.
#include <stdexcept>
#include <string>

namespace esplab {

class LoadError : public std::runtime_error {
 public:
  LoadError(std::string file, std::string where, std::string reason)
      : std::runtime_error(format(file, where, reason)),
        file_(std::move(file)),
        where_(std::move(where)),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }
  // JSON key path such as "wheels.front.radius_m", or "line 12" for line-based files.
  const std::string& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string format(const std::string& file, const std::string& where,
                            const std::string& reason) {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (!where.empty()) s += ": " + where;
    return s + ": " + reason;
  }
  std::string file_, where_, reason_;
};

}  // namespace esplab
