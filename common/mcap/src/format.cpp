#include "fcs/mcap/format.hpp"

#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define FCS_MCAP_CRC_CLMUL 1
#endif

namespace fcs::mcap {

namespace {

// Slicing-by-8 tables: table[0] is the classic byte-wise table, table[k][b] is the CRC of byte b
// followed by k zero bytes. Eight bytes per step, ~1-2 GB/s, no dependency on zlib.
struct Crc32Tables {
  std::uint32_t t[8][256];
  constexpr Crc32Tables() : t{} {
    for (std::uint32_t b = 0; b < 256; ++b) {
      std::uint32_t c = b;
      for (int i = 0; i < 8; ++i) c = (c & 1U) ? (c >> 1) ^ 0xEDB88320U : c >> 1;
      t[0][b] = c;
    }
    for (std::uint32_t b = 0; b < 256; ++b) {
      for (int k = 1; k < 8; ++k) t[k][b] = (t[k - 1][b] >> 8) ^ t[0][t[k - 1][b] & 0xFFU];
    }
  }
};

constexpr Crc32Tables kCrcTables{};

// Table-driven update of the raw (not inverted) CRC state.
std::uint32_t crc32_raw_table(std::uint32_t c, const std::uint8_t* p, std::size_t size) {
  const auto& t = kCrcTables.t;
  while (size >= 8) {
    std::uint32_t lo;
    std::uint32_t hi;
    std::memcpy(&lo, p, 4);
    std::memcpy(&hi, p + 4, 4);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    lo = __builtin_bswap32(lo);
    hi = __builtin_bswap32(hi);
#endif
    lo ^= c;
    c = t[7][lo & 0xFFU] ^ t[6][(lo >> 8) & 0xFFU] ^ t[5][(lo >> 16) & 0xFFU] ^ t[4][lo >> 24] ^ t[3][hi & 0xFFU] ^
        t[2][(hi >> 8) & 0xFFU] ^ t[1][(hi >> 16) & 0xFFU] ^ t[0][hi >> 24];
    p += 8;
    size -= 8;
  }
  while (size-- > 0) c = (c >> 8) ^ t[0][(c ^ *p++) & 0xFFU];
  return c;
}

#ifdef FCS_MCAP_CRC_CLMUL
// Carry-less multiplication folding (the method of Intel's "Fast CRC Computation for Generic
// Polynomials Using PCLMULQDQ"): four 128-bit lanes fold 64 bytes per step, then fold into one
// lane; the last 16 folded bytes and the tail go through the table, which saves the Barrett
// reduction. Constants for the reflected polynomial 0xEDB88320: x^(512+32), x^(512-32) and
// x^(128+32), x^(128-32) mod P, bit-reflected. ~10x the table's speed. Requires size >= 64.
__attribute__((target("pclmul,sse4.1"))) inline __m128i load(const std::uint8_t* q) {
  return _mm_loadu_si128(reinterpret_cast<const __m128i*>(q));
}

// x * x^d mod P folded onto y, d given by the constant pair k.
__attribute__((target("pclmul,sse4.1"))) inline __m128i fold(__m128i x, __m128i y, __m128i k) {
  return _mm_xor_si128(_mm_xor_si128(_mm_clmulepi64_si128(x, k, 0x00), _mm_clmulepi64_si128(x, k, 0x11)), y);
}

__attribute__((target("pclmul,sse4.1"))) std::uint32_t crc32_raw_clmul(std::uint32_t c, const std::uint8_t* p,
                                                                       std::size_t size) {
  __m128i x1 = _mm_xor_si128(load(p), _mm_cvtsi32_si128(static_cast<int>(c)));
  __m128i x2 = load(p + 16);
  __m128i x3 = load(p + 32);
  __m128i x4 = load(p + 48);
  p += 64;
  size -= 64;
  const __m128i k512 = _mm_set_epi64x(0x1c6e41596LL, 0x154442bd4LL);
  while (size >= 64) {
    x1 = fold(x1, load(p), k512);
    x2 = fold(x2, load(p + 16), k512);
    x3 = fold(x3, load(p + 32), k512);
    x4 = fold(x4, load(p + 48), k512);
    p += 64;
    size -= 64;
  }
  const __m128i k128 = _mm_set_epi64x(0x0ccaa009eLL, 0x1751997d0LL);
  x1 = fold(x1, x2, k128);
  x1 = fold(x1, x3, k128);
  x1 = fold(x1, x4, k128);
  while (size >= 16) {
    x1 = fold(x1, load(p), k128);
    p += 16;
    size -= 16;
  }
  std::uint8_t folded[16];
  _mm_storeu_si128(reinterpret_cast<__m128i*>(folded), x1);
  return crc32_raw_table(crc32_raw_table(0, folded, 16), p, size);
}

const bool kHaveClmul = __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("sse4.1");
#endif

}  // namespace

std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t size) {
  const auto* p = static_cast<const std::uint8_t*>(data);
#ifdef FCS_MCAP_CRC_CLMUL
  if (size >= 128 && kHaveClmul) return ~crc32_raw_clmul(~crc, p, size);
#endif
  return ~crc32_raw_table(~crc, p, size);
}

std::string_view opcode_name(std::uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::Header:
      return "Header";
    case Opcode::Footer:
      return "Footer";
    case Opcode::Schema:
      return "Schema";
    case Opcode::Channel:
      return "Channel";
    case Opcode::Message:
      return "Message";
    case Opcode::Chunk:
      return "Chunk";
    case Opcode::MessageIndex:
      return "Message Index";
    case Opcode::ChunkIndex:
      return "Chunk Index";
    case Opcode::Attachment:
      return "Attachment";
    case Opcode::AttachmentIndex:
      return "Attachment Index";
    case Opcode::Statistics:
      return "Statistics";
    case Opcode::Metadata:
      return "Metadata";
    case Opcode::MetadataIndex:
      return "Metadata Index";
    case Opcode::SummaryOffset:
      return "Summary Offset";
    case Opcode::DataEnd:
      return "Data End";
  }
  return "unknown";
}

std::string_view compression_name(Compression compression) {
  switch (compression) {
    case Compression::None:
      return "";
    case Compression::Zstd:
      return "zstd";
    case Compression::Lz4:
      return "lz4";
  }
  return "";
}

std::optional<Compression> parse_compression(std::string_view name) {
  if (name.empty() || name == "none") return Compression::None;
  if (name == "zstd") return Compression::Zstd;
  if (name == "lz4") return Compression::Lz4;
  return std::nullopt;
}

}  // namespace fcs::mcap
