#include "cloud_file.h"

#include <fstream>

#include "cairn/core/error.h"
#include "cairn/dds/cloud_conversion.h"

namespace cairn::interop {

void writeCloudFile(const PointCloud& cloud, const std::string& path) {
  dds::MessageHeader header;
  header.frame_id = "camera";
  const sensor_msgs::msg::PointCloud2 m = dds::toMsg(cloud, header);
  std::ofstream out(path, std::ios::binary);
  throwInputErrorUnless(out.good(), path + ": cannot be written");
  auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.put(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  auto str = [&](const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out.write(s.data(), static_cast<std::streamsize>(s.size()));
  };
  out.write("CAIRNPC2", 8);
  u32(m.height());
  u32(m.width());
  u32(m.point_step());
  u32(m.row_step());
  out.put(m.is_bigendian() ? 1 : 0);
  out.put(m.is_dense() ? 1 : 0);
  u32(static_cast<std::uint32_t>(m.fields().size()));
  for (const auto& f : m.fields()) {
    str(f.name());
    u32(f.offset());
    out.put(static_cast<char>(f.datatype()));
    u32(f.count());
  }
  str(m.header().frame_id());
  const std::uint64_t n = m.data().size();
  u32(static_cast<std::uint32_t>(n & 0xffffffffu));
  u32(static_cast<std::uint32_t>(n >> 32));
  out.write(reinterpret_cast<const char*>(m.data().data()), static_cast<std::streamsize>(n));
  throwInputErrorUnless(out.good(), path + ": write failed");
}

}  // namespace cairn::interop
