#pragma once
// MCAP file format (https://mcap.dev/spec), major version 0: the constants, record opcodes and
// the CRC-32 that both the writer and the reader use. Everything in the format is little-endian.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace fcs::mcap {

// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n', at the start and at the end of every file.
inline constexpr std::array<std::uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

// "Chunk", "Message", ... for error messages; "unknown" for opcodes outside the specification.
std::string_view opcode_name(std::uint8_t opcode);

// Record framing: opcode (1 byte) + content length (uint64).
inline constexpr std::size_t kRecordHeaderSize = 9;
// Footer record: header + summary_start + summary_offset_start + summary_crc.
inline constexpr std::size_t kFooterRecordSize = kRecordHeaderSize + 8 + 8 + 4;
// Data End record: header + data_section_crc.
inline constexpr std::size_t kDataEndRecordSize = kRecordHeaderSize + 4;

// Chunk compression. The names are the MCAP registry's: "zstd", "lz4" (LZ4 frame format), "".
enum class Compression { None, Zstd, Lz4 };
std::string_view compression_name(Compression compression);  // "", "zstd", "lz4"
// Accepts the registry names plus "none" for Compression::None (command-line spelling).
std::optional<Compression> parse_compression(std::string_view name);

// CRC-32 (ISO-HDLC / zlib / IEEE 802.3: reflected polynomial 0xEDB88320, init and xorout
// 0xFFFFFFFF), the one MCAP uses. Incremental: crc32_update(crc32_update(0, a), b) == crc32(ab).
std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size);
inline std::uint32_t crc32(const void* data, std::size_t size) { return crc32_update(0, data, size); }

}  // namespace fcs::mcap
