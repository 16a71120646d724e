#pragma once
/// @file
/// Reading and writing PCD point-cloud files (the Point Cloud Library's format) without PCL.
///
/// The reader accepts PCD v0.7 and the older 0.6/0.5 headers (`COLUMNS` for `FIELDS`, optional
/// `VERSION`, `SIZE`, `TYPE`, `COUNT`, `WIDTH`/`HEIGHT`, `VIEWPOINT`, `POINTS`), with `DATA`
/// `ascii`, `binary` or `binary_compressed` (LZF, fields stored one after the other), organized
/// (HEIGHT > 1) or not. Fields are found by name: `x y z` are required, `rgb` or `rgba`
/// (float-packed or unsigned, 4 bytes) and `label` (any integer type) are optional, every other
/// field is skipped using its SIZE, TYPE and COUNT. Binary data is little-endian (as PCL writes it
/// on the usual machines). VIEWPOINT is parsed and validated but not applied: points are returned
/// as stored (camera frame C for the files cairn uses: x right, y down, z forward, metres).
///
/// The reader never trusts the header: every count is checked against the file before memory is
/// allocated, the LZF decompressor is bounds-checked, and the total number of points is limited
/// to kMaxPcdPoints.

#include <cstdint>
#include <string>
#include <vector>

#include "cairn/core/limits.h"
#include "cairn/core/primitive.h"
#include "cairn/perception/point_cloud_scene.h"

namespace cairn::perception {
using cairn::toString;  // core's overloads stay visible beside this library's

/// The largest number of points (WIDTH x HEIGHT) the reader accepts: limits::kMaxCloudPoints
/// (50 million, about 1 GB of output), as for a DDS cloud. Files declaring more are rejected
/// before any allocation.
inline constexpr std::uint64_t kMaxPcdPoints = limits::kMaxCloudPoints;

/// How the writer stores the point data.
enum class PcdEncoding {
  kAscii,             ///< one text line per point
  kBinary,            ///< packed little-endian records, one per point
  kBinaryCompressed,  ///< fields stored one after the other, LZF-compressed (PCL's format)
};

/// Reads a PCD file into a PointCloud. `points` keeps the file's layout (organized clouds keep
/// their NaN points); `colors` is filled (0x00RRGGBB, alpha dropped) only when the file has an
/// `rgb`/`rgba` field and `labels` only when it has a `label` field.
/// @throws InputError with the message "<path>: <problem>" when the file is missing or
///         unreadable, a header line is missing or malformed, POINTS != WIDTH*HEIGHT, the body
///         does not match the header (truncated data, wrong number of ASCII lines or values,
///         compressed sizes that do not fit the file or decompress to another size), x/y/z are
///         missing, the cloud has more than kMaxPcdPoints points, or no point is finite.
PointCloud readPcd(const std::string& path);

/// Writes `cloud` as a PCD v0.7 file with `FIELDS x y z rgb label` (SIZE 4, TYPE F F F U U, the
/// layout PCL writes for pcl::PointXYZRGBL). Missing colors or labels are written as 0.
/// @throws InputError when the cloud is inconsistent (points.size() != width*height, or colors /
///         labels neither empty nor of the points' length), too large for the encoding, or the file
///         cannot be written.
void writePcd(const std::string& path, const PointCloud& cloud, PcdEncoding encoding);

/// The encoding's name as in the DATA header line ("ascii", "binary", "binary_compressed").
const char* toString(PcdEncoding encoding);

/// LZF compression as in liblzf / PCL (pcl::lzfCompress): returns the compressed bytes, which
/// lzfDecompress restores exactly. Exposed for tests.
std::vector<std::uint8_t> lzfCompress(const std::uint8_t* data, std::size_t size);

/// LZF decompression into exactly `expected_size` bytes, bounds-checked against both buffers.
/// @throws InputError (message without a file name) when the stream is malformed, refers before
///         the start of the output, or does not decompress to exactly `expected_size` bytes.
std::vector<std::uint8_t> lzfDecompress(const std::uint8_t* data, std::size_t size,
                                        std::size_t expected_size);

}  // namespace cairn::perception
