#pragma once
// Reading and writing whole files. Every file boomsph writes goes through write_file_atomic, so it
// is there whole or not at all.
#include <optional>
#include <string>

namespace boomsph {

/// Write `text` to `path` atomically (temporary file in the same folder, fsync, rename). Throws
/// IoError naming the file.
void write_file_atomic(const std::string& path, const std::string& text);

/// The whole content of a file; throws IoError "PATH: cannot be read" when it cannot be opened.
std::string read_file(const std::string& path);

/// The whole content of a file, or "" when it cannot be opened (an optional input).
std::string read_file_or_empty(const std::string& path);

/// `text` as a finite number when the whole of it is one (leading spaces and trailing spaces or
/// tabs allowed), else nothing: the command line's numbers (--vary, --view, --points).
std::optional<double> parse_number_text(const std::string& text);

}  // namespace boomsph
