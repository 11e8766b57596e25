// Animated PNG (APNG) assembled from PNG files: the animation of a run when ffmpeg is not there.
#include "post/png.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>

#include "core/errors.hpp"
#include "io/files.hpp"

namespace boomsph {

namespace {

std::uint32_t crc32_of(const unsigned char* d, std::size_t n, std::uint32_t crc = 0) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ d[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void put32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s += static_cast<char>((v >> (8 * k)) & 0xFF);
}
void put16(std::string& s, std::uint16_t v) {
  s += static_cast<char>(v >> 8);
  s += static_cast<char>(v & 0xFF);
}
std::uint32_t get32(const std::string& s, std::size_t p) {
  return (std::uint32_t{static_cast<unsigned char>(s[p])} << 24) | (std::uint32_t{static_cast<unsigned char>(s[p + 1])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(s[p + 2])} << 8) | std::uint32_t{static_cast<unsigned char>(s[p + 3])};
}

void chunk(std::string& out, const char type[4], const std::string& data) {
  put32(out, static_cast<std::uint32_t>(data.size()));
  std::string td(type, 4);
  td += data;
  out += td;
  put32(out, crc32_of(reinterpret_cast<const unsigned char*>(td.data()), td.size()));
}

struct PngParts {
  std::string ihdr;
  std::vector<std::string> idat;
};

bool parse_png(const std::string& s, PngParts& out) {
  static const char sig[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  if (s.size() < 8 || std::memcmp(s.data(), sig, 8) != 0) return false;
  std::size_t p = 8;
  while (p + 12 <= s.size()) {
    const std::uint32_t len = get32(s, p);
    if (len > s.size() - p - 12) return false;
    const std::string type = s.substr(p + 4, 4);
    if (type == "IHDR") out.ihdr = s.substr(p + 8, len);
    else if (type == "IDAT") out.idat.push_back(s.substr(p + 8, len));
    else if (type == "IEND") break;
    p += 12 + len;
  }
  return out.ihdr.size() == 13 && !out.idat.empty();
}

}  // namespace

int write_apng(const std::vector<std::string>& files, int fps, const std::string& path) {
  fps = std::clamp(fps, 1, 100);
  std::vector<PngParts> frames;
  for (const auto& f : files) {
    PngParts p;
    std::string s;
    try {
      s = read_file(f);
    } catch (const IoError& e) {
      fmt::print(stderr, "boomsph: warning: {}; frame left out of the animation\n", e.what());
      continue;
    }
    if (!parse_png(s, p)) {
      fmt::print(stderr, "boomsph: warning: {}: not a PNG; frame left out of the animation\n", f);
      continue;
    }
    if (!frames.empty() && p.ihdr != frames.front().ihdr) {
      fmt::print(stderr, "boomsph: warning: {}: size differs from the first frame; left out of the animation\n", f);
      continue;
    }
    frames.push_back(std::move(p));
  }
  if (frames.empty()) throw IoError(fmt::format("{}: no frame to animate", path));
  const std::string& ihdr = frames.front().ihdr;
  const std::uint32_t w = get32(ihdr, 0), h = get32(ihdr, 4);
  std::string out("\x89PNG\r\n\x1a\n", 8);
  chunk(out, "IHDR", ihdr);
  {
    std::string ac;
    put32(ac, static_cast<std::uint32_t>(frames.size()));
    put32(ac, 0);  // loop forever
    chunk(out, "acTL", ac);
  }
  std::uint32_t seq = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    std::string fc;
    put32(fc, seq++);
    put32(fc, w), put32(fc, h), put32(fc, 0), put32(fc, 0);
    // hold the last frame a little longer
    put16(fc, static_cast<std::uint16_t>(k + 1 == frames.size() ? 2 * fps : 1));
    put16(fc, static_cast<std::uint16_t>(fps));
    fc += '\0';  // dispose: none
    fc += '\0';  // blend: source
    chunk(out, "fcTL", fc);
    for (const auto& d : frames[k].idat) {
      if (k == 0) {
        chunk(out, "IDAT", d);
      } else {
        std::string fd;
        put32(fd, seq++);
        fd += d;
        chunk(out, "fdAT", fd);
      }
    }
  }
  chunk(out, "IEND", "");
  write_file_atomic(path, out);
  return static_cast<int>(frames.size());
}

}  // namespace boomsph
