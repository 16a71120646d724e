#pragma once
// The LZF codec of PCD's binary_compressed bodies (liblzf's format, as PCL writes it). The public
// lzfCompress / lzfDecompress are declared in cairn/perception/pcd_io.h.
#include <cstddef>
#include <cstdint>

namespace cairn::perception {

/// LZF encodes at most 264 output bytes in 3 input bytes, so no valid stream expands beyond 88x.
inline constexpr std::uint64_t kMaxLzfRatio = 88;

/// Decompresses LZF `data` into `out` (expected_size bytes, every one written on success).
/// @throws InputError (without a file name) when the stream is malformed, refers before the
///         start of the output, or does not decompress to exactly expected_size bytes.
void lzfDecompressInto(const std::uint8_t* data, std::size_t size, std::uint8_t* out,
                       std::size_t expected_size);

}  // namespace cairn::perception
