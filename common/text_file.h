#pragma once
// Reading a settings or data file a person handed us: one place that says clearly why a file
// cannot be read (missing, a directory, no permission, too large), so every loader names the
// file and the reason the same way.
#include <cstddef>
#include <string>
#include <string_view>

namespace esplab {

// Largest file any loader reads whole [bytes]. Real inputs are far smaller (a car file is a few
// kB, a 10 km circuit CSV about 100 kB, an hour of input log a few MB); the limit turns a wrong
// path (a disk image, /dev/zero) into an error instead of an out-of-memory kill.
constexpr std::size_t kMaxInputFileBytes = 256u << 20;

// The whole file as bytes. Throws LoadError(path, "", reason) with reasons such as
// "cannot open file: No such file or directory", "is a directory, expected a file",
// "file is larger than 256 MB".
std::string readTextFile(const std::string& path);

// Drops a leading UTF-8 byte-order mark (EF BB BF): editors on Windows write one, and it is not
// part of the first line's text.
std::string_view stripUtf8Bom(std::string_view text);

// Quotes at most `max_chars` of a value for an error message, with "… (N bytes)" when cut, so
// a 100 MB line does not become a 100 MB message.
std::string quoteForError(std::string_view value, std::size_t max_chars = 40);

}  // namespace esplab
