// Checksums over the files cohesim writes and later reads back: a CRC-32 (zlib's, the polynomial of
// ISO 3309 / ITU-T V.42) with the length, so that a flipped, cut or extended file is never trusted.
// Text files carry them on their last line; checkpoints in their header; run directories in a manifest.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace cohesim {

uint32_t crc32_of(std::string_view bytes, uint32_t crc = 0);  // crc: the CRC of the bytes before these
uint32_t crc32_of_file(const std::string& path, uint64_t* bytes = nullptr);

// A text file's check line: "# cohesim-check crc32=XXXXXXXX bytes=N", over every byte before it.
std::string with_check_line(const std::string& content);

enum class TextCheck { ok, missing, mismatch };
struct CheckedText {
  TextCheck status = TextCheck::missing;
  std::string body;    // the content before the check line (all of it when the line is missing)
  std::string detail;  // why it failed, for the message
};
CheckedText check_text(const std::string& data);

}  // namespace cohesim
