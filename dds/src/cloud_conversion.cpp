#include "cairn/dds/cloud_conversion.h"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <optional>

#include "cairn/core/error.h"

namespace cairn::dds {
namespace {

namespace pf = sensor_msgs::msg::PointField_Constants;

constexpr std::uint32_t kXyzStep = 12;

void putU32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
  p[2] = static_cast<std::uint8_t>(v >> 16);
  p[3] = static_cast<std::uint8_t>(v >> 24);
}

std::uint32_t floatBits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

sensor_msgs::msg::PointField field(const char* name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::msg::PointField f;
  f.name(name);
  f.offset(offset);
  f.datatype(type);
  f.count(1);
  return f;
}

int typeSize(std::uint8_t datatype) {
  switch (datatype) {
    case pf::INT8:
    case pf::UINT8:
      return 1;
    case pf::INT16:
    case pf::UINT16:
      return 2;
    case pf::INT32:
    case pf::UINT32:
    case pf::FLOAT32:
      return 4;
    case pf::FLOAT64:
      return 8;
    default:
      return 0;
  }
}

/// Reads one field of one point; byte order by `big_endian`.
class FieldReader {
 public:
  FieldReader(const sensor_msgs::msg::PointField& f, bool big_endian)
      : offset_(f.offset()), type_(f.datatype()), size_(typeSize(f.datatype())),
        big_endian_(big_endian) {}

  std::uint64_t raw(const std::uint8_t* point) const {
    std::uint64_t v = 0;
    const std::uint8_t* p = point + offset_;
    for (int i = 0; i < size_; ++i) {
      const int shift = big_endian_ ? 8 * (size_ - 1 - i) : 8 * i;
      v |= static_cast<std::uint64_t>(p[i]) << shift;
    }
    return v;
  }
  float asFloat(const std::uint8_t* point) const {
    const std::uint64_t v = raw(point);
    if (type_ == pf::FLOAT64) {
      double d;
      std::memcpy(&d, &v, sizeof d);
      return static_cast<float>(d);
    }
    const std::uint32_t u = static_cast<std::uint32_t>(v);
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
  }
  /// Integer value (sign-extended for signed types).
  std::int64_t asInteger(const std::uint8_t* point) const {
    const std::uint64_t v = raw(point);
    switch (type_) {
      case pf::INT8:
        return static_cast<std::int8_t>(v);
      case pf::INT16:
        return static_cast<std::int16_t>(v);
      case pf::INT32:
        return static_cast<std::int32_t>(v);
      default:
        return static_cast<std::int64_t>(v);
    }
  }

 private:
  std::uint32_t offset_;
  std::uint8_t type_;
  int size_;
  bool big_endian_;
};

bool isIntegerType(std::uint8_t t) {
  return t == pf::INT8 || t == pf::UINT8 || t == pf::INT16 || t == pf::UINT16 ||
         t == pf::INT32 || t == pf::UINT32;
}

}  // namespace

sensor_msgs::msg::PointCloud2 toMsg(const PointCloud& cloud, const MessageHeader& header) {
  const std::uint64_t n = cloud.points.size();
  throwInputErrorUnless(n == static_cast<std::uint64_t>(cloud.width) * cloud.height,
                        "cloud: " + std::to_string(n) + " points but width x height = " +
                            std::to_string(cloud.width) + " x " + std::to_string(cloud.height));
  throwInputErrorUnless(cloud.colors.empty() || cloud.colors.size() == n,
                        "cloud: colours are neither empty nor one per point");
  throwInputErrorUnless(cloud.labels.empty() || cloud.labels.size() == n,
                        "cloud: labels are neither empty nor one per point");
  const bool has_rgb = !cloud.colors.empty();
  const bool has_label = !cloud.labels.empty();
  std::uint32_t step = kXyzStep;
  const std::uint32_t rgb_offset = step;
  if (has_rgb) step += 4;
  const std::uint32_t label_offset = step;
  if (has_label) step += 4;
  throwInputErrorUnless(static_cast<std::uint64_t>(cloud.width) * step <=
                                std::numeric_limits<std::uint32_t>::max() &&
                            n * step <= std::numeric_limits<std::uint32_t>::max(),
                        "cloud: " + std::to_string(n) + " points do not fit a PointCloud2");

  sensor_msgs::msg::PointCloud2 msg;
  msg.header(toStdHeader(header));
  msg.height(cloud.height);
  msg.width(cloud.width);
  msg.fields().push_back(field("x", 0, pf::FLOAT32));
  msg.fields().push_back(field("y", 4, pf::FLOAT32));
  msg.fields().push_back(field("z", 8, pf::FLOAT32));
  if (has_rgb) msg.fields().push_back(field("rgb", rgb_offset, pf::FLOAT32));
  if (has_label) msg.fields().push_back(field("label", label_offset, pf::UINT32));
  msg.is_bigendian(false);
  msg.point_step(step);
  msg.row_step(step * cloud.width);
  std::vector<std::uint8_t>& data = msg.data();
  data.resize(n * step);
  bool dense = true;
  for (std::uint64_t i = 0; i < n; ++i) {
    std::uint8_t* p = data.data() + i * step;
    const Eigen::Vector3f& q = cloud.points[i];
    if (!q.allFinite()) dense = false;
    putU32(p + 0, floatBits(q.x()));
    putU32(p + 4, floatBits(q.y()));
    putU32(p + 8, floatBits(q.z()));
    if (has_rgb) putU32(p + rgb_offset, cloud.colors[i] & 0x00FFFFFFu);
    if (has_label) putU32(p + label_offset, cloud.labels[i]);
  }
  msg.is_dense(dense);
  return msg;
}

PointCloud fromMsg(const sensor_msgs::msg::PointCloud2& msg, const MessageLimits& limits,
                   MessageHeader* header) {
  const std::string what = "PointCloud2: ";
  const MessageHeader received = fromStdHeader(msg.header(), limits);
  const std::uint64_t width = msg.width();
  const std::uint64_t height = msg.height();
  const std::uint64_t n = width * height;
  throwInputErrorUnless(n > 0, what + "no points (width " + std::to_string(width) + ", height " +
                                   std::to_string(height) + ")");
  throwInputErrorUnless(n <= limits.max_points,
                        what + std::to_string(n) + " points, more than the limit " +
                            std::to_string(limits.max_points));
  throwInputErrorUnless(msg.data().size() <= limits.max_cloud_bytes,
                        what + std::to_string(msg.data().size()) +
                            " bytes of data, more than the limit " +
                            std::to_string(limits.max_cloud_bytes));
  throwInputErrorUnless(msg.fields().size() <= limits.max_point_fields,
                        what + std::to_string(msg.fields().size()) +
                            " fields, more than the limit " +
                            std::to_string(limits.max_point_fields));
  const std::uint64_t step = msg.point_step();
  const std::uint64_t row_step = msg.row_step();
  throwInputErrorUnless(step > 0, what + "point_step is 0");
  throwInputErrorUnless(row_step >= width * step,
                        what + "row_step " + std::to_string(row_step) + " < width x point_step " +
                            std::to_string(width * step));
  throwInputErrorUnless(msg.data().size() == row_step * height,
                        what + "data has " + std::to_string(msg.data().size()) +
                            " bytes, row_step x height is " + std::to_string(row_step * height));

  std::map<std::string, const sensor_msgs::msg::PointField*> by_name;
  for (const auto& f : msg.fields()) {
    throwInputErrorUnless(f.name().size() <= limits.max_string,
                          what + "a field name is longer than the limit");
    throwInputErrorUnless(by_name.emplace(f.name(), &f).second,
                          what + "field '" + f.name() + "' appears twice");
    const int size = typeSize(f.datatype());
    throwInputErrorUnless(size > 0, what + "field '" + f.name() + "' has unknown datatype " +
                                        std::to_string(f.datatype()));
    // count 0 occurs in the wild and means one element.
    const std::uint64_t count = std::max<std::uint32_t>(f.count(), 1);
    throwInputErrorUnless(f.offset() + static_cast<std::uint64_t>(size) * count <= step,
                          what + "field '" + f.name() + "' lies outside point_step " +
                              std::to_string(step));
  }
  auto find = [&](const char* name) -> const sensor_msgs::msg::PointField* {
    auto it = by_name.find(name);
    return it == by_name.end() ? nullptr : it->second;
  };
  std::optional<FieldReader> xyz[3];
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const auto* f = find(names[k]);
    throwInputErrorUnless(f != nullptr, what + "field '" + names[k] + "' is missing");
    throwInputErrorUnless(
        (f->datatype() == pf::FLOAT32 || f->datatype() == pf::FLOAT64) && f->count() <= 1,
        what + "field '" + names[k] + "' is not a single FLOAT32 or FLOAT64");
    xyz[k].emplace(*f, msg.is_bigendian());
  }
  std::optional<FieldReader> rgb;
  if (const auto* f = find("rgb") ? find("rgb") : find("rgba")) {
    throwInputErrorUnless((f->datatype() == pf::FLOAT32 || f->datatype() == pf::UINT32 ||
                           f->datatype() == pf::INT32) &&
                              f->count() <= 1,
                          what + "field '" + f->name() +
                              "' is not a single FLOAT32, UINT32 or INT32");
    rgb.emplace(*f, msg.is_bigendian());
  }
  std::optional<FieldReader> label;
  if (const auto* f = find("label")) {
    throwInputErrorUnless(isIntegerType(f->datatype()) && f->count() <= 1,
                          what + "field 'label' is not a single integer");
    label.emplace(*f, msg.is_bigendian());
  }

  PointCloud cloud;
  cloud.width = msg.width();
  cloud.height = msg.height();
  cloud.points.resize(n);
  if (rgb) cloud.colors.resize(n);
  if (label) cloud.labels.resize(n);
  std::uint64_t finite = 0;
  const std::uint8_t* data = msg.data().data();
  for (std::uint64_t r = 0; r < height; ++r) {
    for (std::uint64_t c = 0; c < width; ++c) {
      const std::uint64_t i = r * width + c;
      const std::uint8_t* p = data + r * row_step + c * step;
      Eigen::Vector3f q(xyz[0]->asFloat(p), xyz[1]->asFloat(p), xyz[2]->asFloat(p));
      if (q.allFinite()) ++finite;
      cloud.points[i] = q;
      // The packed colour is the low 24 bits, whatever the field's declared type.
      if (rgb) cloud.colors[i] = static_cast<std::uint32_t>(rgb->raw(p)) & 0x00FFFFFFu;
      if (label) {
        const std::int64_t l = label->asInteger(p);
        throwInputErrorUnless(l >= 0, what + "point " + std::to_string(i) + " has label " +
                                          std::to_string(l) + " (negative)");
        cloud.labels[i] = static_cast<std::uint32_t>(l);
      }
    }
  }
  throwInputErrorUnless(finite > 0, what + "no point is finite");
  if (header) *header = received;
  return cloud;
}

}  // namespace cairn::dds
