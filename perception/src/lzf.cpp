#include "lzf.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "cairn/core/error.h"
#include "cairn/perception/pcd_io.h"

namespace cairn::perception {

void lzfDecompressInto(const std::uint8_t* data, std::size_t size, std::uint8_t* out,
                       std::size_t expected_size) {
  std::size_t ip = 0;
  std::size_t op = 0;
  while (ip < size) {
    const unsigned ctrl = data[ip++];
    if (ctrl < 32) {
      const std::size_t n = ctrl + 1;
      if (n > size - ip) throw InputError("LZF literal run goes past the end of the input");
      if (n > expected_size - op)
        throw InputError("LZF data decompresses to more bytes than expected");
      if (ip + 32 <= size && op + 32 <= expected_size) {
        std::memcpy(out + op, data + ip, 32);  // fixed size: no call; the excess is rewritten
      } else {
        std::memcpy(out + op, data + ip, n);
      }
      ip += n;
      op += n;
    } else {
      std::size_t len = ctrl >> 5;
      std::size_t back = (ctrl & 0x1F) << 8;
      if (ip >= size) throw InputError("LZF back reference cut off at the end of the input");
      if (len == 7) {
        len += data[ip++];
        if (ip >= size) throw InputError("LZF back reference cut off at the end of the input");
      }
      back += data[ip++];
      len += 2;
      if (back + 1 > op) throw InputError("LZF back reference before the start of the output");
      if (len > expected_size - op)
        throw InputError("LZF data decompresses to more bytes than expected");
      std::uint8_t* o = out + op;
      const std::uint8_t* r = o - back - 1;
      op += len;
      const std::size_t d = back + 1;  // distance: o[k] = o[k - d]
      if (op + 8 > expected_size) {
        for (std::size_t k = 0; k < len; ++k) o[k] = r[k];  // at the very end: byte by byte
      } else if (d >= 8) {
        // 8-byte steps: each reads only bytes written before it (d >= 8). The last one may
        // write up to 7 bytes past this copy, still inside the output; later data overwrites
        // them.
        for (std::size_t k = 0; k < len; k += 8) std::memcpy(o + k, r + k, 8);
      } else {
        // A short period d (e.g. a repeated 4-byte NaN): the first 8 bytes one by one, then
        // 8-byte steps from D = the smallest multiple of d that is >= 8 back, which holds the
        // same bytes because the output has period d from r on.
        const std::size_t head = std::min<std::size_t>(len, 8);
        for (std::size_t k = 0; k < head; ++k) o[k] = r[k];
        const std::size_t D = d * ((8 + d - 1) / d);
        for (std::size_t k = 8; k < len; k += 8) std::memcpy(o + k, o + k - D, 8);
      }
    }
  }
  if (op != expected_size) {
    throw InputError("LZF data decompresses to " + std::to_string(op) + " bytes, expected " +
                     std::to_string(expected_size));
  }
}

std::vector<std::uint8_t> lzfCompress(const std::uint8_t* data, std::size_t size) {
  constexpr std::size_t kHashBits = 16;
  constexpr std::size_t kMaxLiteral = 32;
  constexpr std::size_t kMaxOffset = 1 << 13;  // offset - 1 fits 13 bits
  constexpr std::size_t kMaxMatch = 264;       // 2 + 7 + 255
  std::vector<std::uint8_t> out;
  out.reserve(size + size / 32 + 16);
  std::vector<std::int64_t> table(std::size_t{1} << kHashBits, -1);
  auto hash = [&](std::size_t i) {
    const std::uint32_t v =
        (std::uint32_t{data[i]} << 16) | (std::uint32_t{data[i + 1]} << 8) | data[i + 2];
    return static_cast<std::size_t>((v * 2654435761u) >> (32 - kHashBits));
  };
  std::size_t literal_start = 0;
  auto flush_literals = [&](std::size_t end) {
    while (literal_start < end) {
      const std::size_t n = std::min(kMaxLiteral, end - literal_start);
      out.push_back(static_cast<std::uint8_t>(n - 1));
      out.insert(out.end(), data + literal_start, data + literal_start + n);
      literal_start += n;
    }
  };
  std::size_t i = 0;
  while (i < size) {
    if (i + 2 < size) {
      const std::size_t h = hash(i);
      const std::int64_t ref = table[h];
      table[h] = static_cast<std::int64_t>(i);
      if (ref >= 0 && i - static_cast<std::size_t>(ref) - 1 < kMaxOffset &&
          std::memcmp(data + ref, data + i, 3) == 0) {
        const auto r = static_cast<std::size_t>(ref);
        const std::size_t max_len = std::min(kMaxMatch, size - i);
        std::size_t len = 3;
        while (len < max_len && data[r + len] == data[i + len]) ++len;
        flush_literals(i);
        const std::size_t off = i - r - 1;
        const std::size_t l = len - 2;
        if (l < 7) {
          out.push_back(static_cast<std::uint8_t>((l << 5) | (off >> 8)));
        } else {
          out.push_back(static_cast<std::uint8_t>((7 << 5) | (off >> 8)));
          out.push_back(static_cast<std::uint8_t>(l - 7));
        }
        out.push_back(static_cast<std::uint8_t>(off & 0xFF));
        for (std::size_t j = i + 1; j < i + len && j + 2 < size; ++j) {
          table[hash(j)] = static_cast<std::int64_t>(j);
        }
        i += len;
        literal_start = i;
        continue;
      }
    }
    ++i;
  }
  flush_literals(size);
  return out;
}

std::vector<std::uint8_t> lzfDecompress(const std::uint8_t* data, std::size_t size,
                                        std::size_t expected_size) {
  std::vector<std::uint8_t> out(expected_size);
  lzfDecompressInto(data, size, out.data(), expected_size);
  return out;
}

}  // namespace cairn::perception
