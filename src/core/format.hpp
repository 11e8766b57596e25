#pragma once
// printf-style formatting into a std::string, for the core's messages (the core links no
// formatting library).
#include <cstdarg>
#include <cstdio>
#include <string>

namespace boomsph {

[[gnu::format(printf, 1, 2)]] inline std::string strprintf(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  va_list ap2;
  va_copy(ap2, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, ap);
  va_end(ap);
  std::string s(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(s.data(), s.size() + 1, fmt, ap2);
  va_end(ap2);
  return s;
}

}  // namespace boomsph
