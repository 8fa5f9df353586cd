#include "engine/checked_file.hpp"

#include <zlib.h>

#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <vector>

#include "engine/errors.hpp"

namespace cohesim {
namespace {

constexpr std::string_view kCheckPrefix = "# cohesim-check ";

}  // namespace

uint32_t crc32_of(std::string_view bytes, uint32_t crc) {
  uLong c = crc;
  // zlib takes uInt lengths: feed it in pieces below 2^30.
  for (size_t at = 0; at < bytes.size();) {
    const size_t n = std::min<size_t>(bytes.size() - at, size_t(1) << 30);
    c = ::crc32(c, reinterpret_cast<const Bytef*>(bytes.data() + at), uInt(n));
    at += n;
  }
  return uint32_t(c);
}

uint32_t crc32_of_file(const std::string& path, uint64_t* bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  std::vector<char> buf(size_t(1) << 20);
  uint32_t crc = 0;
  uint64_t total = 0;
  while (in) {
    in.read(buf.data(), std::streamsize(buf.size()));
    const auto n = size_t(in.gcount());
    crc = crc32_of({buf.data(), n}, crc);
    total += n;
  }
  if (in.bad()) throw InputError(path + ": read failed");
  if (bytes) *bytes = total;
  return crc;
}

std::string with_check_line(const std::string& content) {
  char line[80];
  std::snprintf(line, sizeof line, "%scrc32=%08" PRIx32 " bytes=%zu\n", kCheckPrefix.data(), crc32_of(content),
                content.size());
  std::string out = content;
  if (!out.empty() && out.back() != '\n') out += '\n';  // the line starts a line
  return out + line;
}

CheckedText check_text(const std::string& data) {
  CheckedText r;
  std::string_view d(data);
  if (!d.empty() && d.back() == '\n') d.remove_suffix(1);
  const size_t start = d.rfind('\n') == std::string_view::npos ? 0 : d.rfind('\n') + 1;
  const std::string_view last = d.substr(start);
  r.body = data.substr(0, start);
  if (last.substr(0, kCheckPrefix.size()) != kCheckPrefix) {
    r.body = data;
    r.detail = "no check line";
    return r;
  }
  unsigned crc = 0;
  unsigned long long bytes = 0;
  char tail = 0;
  const std::string fields(last.substr(kCheckPrefix.size()));
  if (std::sscanf(fields.c_str(), "crc32=%8x bytes=%llu%c", &crc, &bytes, &tail) != 2) {
    r.status = TextCheck::mismatch;
    r.detail = "malformed check line";
    return r;
  }
  // with_check_line may have ended the content with a newline of its own.
  std::string_view body(r.body);
  const bool fits = bytes == body.size() || (bytes + 1 == body.size() && body.back() == '\n');
  if (fits) body = body.substr(0, bytes);
  if (!fits || crc32_of(body) != crc) {
    r.status = TextCheck::mismatch;
    char msg[120];
    std::snprintf(msg, sizeof msg, "content (%zu bytes) does not match its check line (%llu bytes, crc32 %08x)",
                  body.size(), bytes, crc);
    r.detail = msg;
    return r;
  }
  r.body = std::string(body);
  r.status = TextCheck::ok;
  return r;
}

}  // namespace cohesim
