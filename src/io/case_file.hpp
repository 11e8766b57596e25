#pragma once
// Reading a case from a TOML case file (docs/case-format.md) with toml++: every key is checked
// for type and range, every unknown key is an error, and every message names the file, the line
// and the dotted key.
#include <string>
#include <vector>

#include "flume/case.hpp"

namespace boomsph {

/// Load a case file, applying "section.key=value" overrides first.
/// Throws CaseError naming file, line and key.
Case load_case(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parse a case from a string (for tests and the fuzzer); `name` is used in messages.
Case parse_case(const std::string& text, const std::string& name,
                const std::vector<std::string>& overrides = {});

}  // namespace boomsph
