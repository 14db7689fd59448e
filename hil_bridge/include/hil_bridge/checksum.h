#pragma once
// Message counters and checksums as CAN ECUs use them, configured per message by a bridge
// mapping. Everything here is real-time safe: no allocation, no exception.

#include <cstdint>
#include <span>

#include "hil_bridge/dbc.h"

namespace hilrig::checksum {

/// CRC-8/SAE-J1850: poly 0x1D, init 0xFF, xor-out 0xFF, not reflected (check "123456789" ->
/// 0x4B).
std::uint8_t Crc8SaeJ1850(std::span<const std::uint8_t> data);

/// The bare CRC-8 poly 0x1D register update, no final XOR: continue a CRC from `crc`.
/// Crc8Poly1D(data, 0x00) is CRC-8 with init 0x00 and xor-out 0x00 (catalogued as
/// CRC-8/GSM-A, check 0x37), which is what AUTOSAR E2E Profile 1 computes.
std::uint8_t Crc8Poly1D(std::span<const std::uint8_t> data, std::uint8_t crc = 0x00);

/// XOR of all bytes.
std::uint8_t Xor8(std::span<const std::uint8_t> data);
/// Sum of all bytes mod 256.
std::uint8_t Sum8(std::span<const std::uint8_t> data);

/// AUTOSAR E2E Profile 1 data ID inclusion (E2E_P01DataIDMode).
enum class DataIdMode : std::uint8_t {
  kBoth,         ///< low byte then high byte of the data ID (variant 1A)
  kAlternating,  ///< low byte for even counters, high byte for odd ones (variant 1B)
  kLow,          ///< low byte only
  kNibble,       ///< low byte in the CRC, high byte's low nibble sent in the frame (1C)
};

/// E2E Profile 1 configuration (E2E_P01ConfigType, the parts the protocol needs). Offsets are
/// in bits from the start of the payload; the counter and nibble offsets are multiples of 4,
/// the CRC offset a multiple of 8.
struct E2eP01Config {
  std::uint16_t data_id = 0;
  DataIdMode mode = DataIdMode::kBoth;
  std::uint16_t crc_offset_bits = 0;
  std::uint16_t counter_offset_bits = 8;
  std::uint16_t nibble_offset_bits = 12;
  std::uint16_t data_length_bits = 64;  ///< the protected length (bytes covered * 8)
};

/// The Profile 1 CRC for `payload` with `counter`: CRC-8 poly 0x1D, start 0x00, final XOR 0x00
/// over the data ID bytes of the mode, then the data bytes of the protected length except the
/// CRC byte. (AUTOSAR calls Crc_CalculateCRC8 with start value 0xFF and IsFirstCall FALSE and
/// XORs the result with 0xFF; the library's own 0xFF XORs cancel, leaving start/XOR 0x00.)
/// @pre payload.size() * 8 >= data_length_bits
std::uint8_t E2eP01Crc(const E2eP01Config& config, std::uint8_t counter,
                       std::span<const std::uint8_t> payload);

/// Writes the counter (0..14, taken mod 15) into its nibble, the data ID nibble (kNibble) and
/// the CRC. Returns false (payload untouched) when the payload is shorter than the config.
bool E2eP01Protect(const E2eP01Config& config, std::uint8_t counter,
                   std::span<std::uint8_t> payload);

/// The counter nibble of a Profile 1 frame.
std::uint8_t E2eP01Counter(const E2eP01Config& config, std::span<const std::uint8_t> payload);

/// Whether a received frame's CRC (and, for kNibble, the data ID nibble) is right.
bool E2eP01Check(const E2eP01Config& config, std::span<const std::uint8_t> payload);

/// A rolling message counter of `bits` bits (1..32) counting 0 .. modulo-1, where modulo is
/// 2^bits unless `modulo` says otherwise (E2E Profile 1 counts 0..14: modulo 15).
struct RollingCounter {
  std::uint8_t bits = 4;
  std::uint32_t modulo = 0;  ///< 0 = 2^bits

  std::uint32_t Modulo() const {
    return modulo != 0 ? modulo : static_cast<std::uint32_t>(1ULL << bits);
  }
  std::uint32_t Next(std::uint32_t value) const { return (value + 1) % Modulo(); }
  /// How far `now` is ahead of `previous` (0 = repeated, 1 = the next one, ...).
  std::uint32_t Delta(std::uint32_t previous, std::uint32_t now) const {
    const std::uint32_t m = Modulo();
    return (now % m + m - previous % m) % m;
  }
};

/// Which checksum a message carries.
enum class ChecksumKind : std::uint8_t { kNone, kCrc8SaeJ1850, kE2eP01, kXor8, kSum8 };

/// The checksum of one message as a bridge mapping configures it.
struct ChecksumConfig {
  ChecksumKind kind = ChecksumKind::kNone;
  std::uint16_t byte_index = 0;    ///< the checksum byte (kE2eP01: e2e.crc_offset_bits / 8)
  std::uint16_t length_bytes = 0;  ///< bytes covered, including the checksum byte; 0 = all
  E2eP01Config e2e;                ///< kE2eP01 only
};

/// Counter and checksum of one message: `counter` is a DBC signal (may be invalid for none).
/// For kE2eP01 the counter is written by the E2E rules and `counter` is ignored.
class MessageProtection {
 public:
  MessageProtection() = default;
  MessageProtection(dbc::SignalRef counter, ChecksumConfig checksum, RollingCounter rolling);

  /// The checksum over the covered bytes except the checksum byte.
  /// @pre payload covers length_bytes and the checksum byte. Real-time safe.
  std::uint8_t Compute(std::span<const std::uint8_t> payload, std::uint32_t counter) const;
  /// Writes `counter` into its signal (or E2E nibble) and then the checksum byte.
  /// Returns false, payload untouched, when the payload is too short. Real-time safe.
  bool Apply(std::uint32_t counter, std::span<std::uint8_t> payload) const;
  /// Checks a received frame's checksum. Real-time safe.
  bool Verify(std::span<const std::uint8_t> payload) const;
  /// The received counter (signal or E2E nibble), 0 when the message has none.
  std::uint32_t ReadCounter(std::span<const std::uint8_t> payload) const;

  /// Whether frames carry a rolling counter (a counter signal, or the E2E profile's nibble).
  bool has_counter() const { return counter_.valid() || checksum_.kind == ChecksumKind::kE2eP01; }
  const RollingCounter& rolling() const { return rolling_; }
  const ChecksumConfig& checksum() const { return checksum_; }

 private:
  std::size_t Covered(std::size_t payload_size) const;
  dbc::SignalRef counter_;
  ChecksumConfig checksum_;
  RollingCounter rolling_;
};

}  // namespace hilrig::checksum
