#pragma once
// A byte buffer for checkpoints: plain values and vectors of them, in order. The file around it
// (name, atomic write, header) is io/checkpoint's; components write their own state with it.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace boomsph {

/// Thrown when a buffer is shorter than what is read from it, or a length in it is absurd.
class ArchiveError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

struct ArchiveWriter {
  std::string buf;
  template <class T> void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    buf.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T> void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    if (!v.empty()) buf.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    buf += s;
  }
};

struct ArchiveReader {
  const std::string& buf;
  std::size_t pos = 0;
  void need(std::size_t n) const {
    if (n > buf.size() || pos + n > buf.size()) throw ArchiveError("truncated or corrupt");
  }
  template <class T> T pod() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, buf.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
  template <class T> std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    if (n > buf.size()) throw ArchiveError("corrupt (a length beyond the file)");
    need(n * sizeof(T));
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), buf.data() + pos, n * sizeof(T));
    pos += n * sizeof(T);
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s = buf.substr(pos, n);
    pos += n;
    return s;
  }
};

}  // namespace boomsph
