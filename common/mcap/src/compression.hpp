#pragma once
// Chunk compression with Debian's libzstd and liblz4 (LZ4 frame format, as MCAP requires).
// Contexts are created once and reused for every chunk.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fcs/mcap/format.hpp"

struct ZSTD_CCtx_s;
struct ZSTD_DCtx_s;
struct LZ4F_cctx_s;
struct LZ4F_dctx_s;

namespace fcs::mcap::detail {

class Compressor {
 public:
  // level: zstd level (0: zstd's default, 3) or LZ4 acceleration level (0: fast default).
  Compressor(Compression compression, int level);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  Compression compression() const { return compression_; }
  // Largest output compress() can produce for `size` input bytes.
  std::size_t bound(std::size_t size) const;
  // Compresses src into dst (capacity >= bound(size)); returns the compressed size. Throws
  // std::runtime_error if the library fails (it does not for a large enough dst).
  std::size_t compress(const std::uint8_t* src, std::size_t size, std::uint8_t* dst, std::size_t capacity);

 private:
  Compression compression_;
  int level_;
  ZSTD_CCtx_s* zstd_ = nullptr;
  LZ4F_cctx_s* lz4_ = nullptr;
};

class Decompressor {
 public:
  Decompressor();
  ~Decompressor();
  Decompressor(const Decompressor&) = delete;
  Decompressor& operator=(const Decompressor&) = delete;

  // Decompresses src into dst, which must turn out exactly `size` bytes long. Returns false with a
  // reason in *error if the data is corrupt or of a different size.
  bool decompress(Compression compression, const std::uint8_t* src, std::size_t src_size, std::uint8_t* dst,
                  std::size_t size, std::string* error);

 private:
  ZSTD_DCtx_s* zstd_ = nullptr;
  LZ4F_dctx_s* lz4_ = nullptr;
};

}  // namespace fcs::mcap::detail
