#pragma once
// CRC-32 as zlib and MCAP compute it (IEEE 802.3, reflected polynomial 0xEDB88320, initial value
// and final XOR 0xFFFFFFFF; crc32("123456789") == 0xCBF43926).

#include <cstdint>
#include <span>

namespace hilrig::exporter {

class Crc32 {
 public:
  void Update(std::span<const std::uint8_t> data);
  std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

/// CRC-32 of one buffer.
std::uint32_t ComputeCrc32(std::span<const std::uint8_t> data);

}  // namespace hilrig::exporter
