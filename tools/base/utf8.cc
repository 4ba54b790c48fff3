#include "tools/base/utf8.h"

#include <cstdint>
#include <cstdio>

#include "tools/base/error.h"

namespace asmv {

std::optional<size_t> FirstInvalidUtf8(std::string_view text) {
  const auto byte = [&text](size_t k) { return static_cast<uint8_t>(text[k]); };
  for (size_t k = 0; k < text.size();) {
    const uint8_t lead = byte(k);
    int length = 0;
    uint32_t code = 0, smallest = 0;
    if (lead < 0x80) {
      ++k;
      continue;
    } else if ((lead & 0xE0) == 0xC0) {
      length = 2, code = lead & 0x1F, smallest = 0x80;
    } else if ((lead & 0xF0) == 0xE0) {
      length = 3, code = lead & 0x0F, smallest = 0x800;
    } else if ((lead & 0xF8) == 0xF0) {
      length = 4, code = lead & 0x07, smallest = 0x10000;
    } else {
      return k;
    }
    if (k + length > text.size()) return k;
    for (int c = 1; c < length; ++c) {
      if ((byte(k + c) & 0xC0) != 0x80) return k;
      code = (code << 6) | (byte(k + c) & 0x3F);
    }
    if (code < smallest || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return k;
    k += length;
  }
  return std::nullopt;
}

void RequireUtf8(std::string_view text, const std::string& name) {
  const std::optional<size_t> bad = FirstInvalidUtf8(text);
  if (!bad) return;
  size_t line = 1, column = 1;
  for (size_t k = 0; k < *bad; ++k) {
    if (text[k] == '\n') {
      ++line, column = 1;
    } else if ((static_cast<uint8_t>(text[k]) & 0xC0) != 0x80) {
      ++column;  // count characters, not continuation bytes
    }
  }
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(static_cast<uint8_t>(text[*bad])));
  throw Error(name + ":" + std::to_string(line) + ":" + std::to_string(column) +
              ": not valid UTF-8 text (byte " + hex + ")");
}

}  // namespace asmv
