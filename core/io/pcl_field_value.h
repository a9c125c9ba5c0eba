#pragma once
// Internal to core/io's PCL adapters: one field value of a PCLPointCloud2 record as double.
#include <pcl/PCLPointField.h>

#include <cstdint>
#include <cstring>

namespace umf::io::detail {

inline double pclFieldValue(const uint8_t* p, uint8_t datatype) {
  auto as = [p](auto value) {
    std::memcpy(&value, p, sizeof(value));
    return double(value);
  };
  switch (datatype) {
    case pcl::PCLPointField::INT8:
      return as(int8_t{});
    case pcl::PCLPointField::UINT8:
      return as(uint8_t{});
    case pcl::PCLPointField::INT16:
      return as(int16_t{});
    case pcl::PCLPointField::UINT16:
      return as(uint16_t{});
    case pcl::PCLPointField::INT32:
      return as(int32_t{});
    case pcl::PCLPointField::UINT32:
      return as(uint32_t{});
    case pcl::PCLPointField::FLOAT64:
      return as(double{});
    default:
      return as(float{});
  }
}

}  // namespace umf::io::detail
