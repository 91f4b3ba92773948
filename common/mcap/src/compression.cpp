#include "compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <stdexcept>

namespace fcs::mcap::detail {

namespace {

LZ4F_preferences_t lz4_preferences(std::size_t content_size, int level) {
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.blockSizeID = LZ4F_max4MB;
  prefs.frameInfo.blockMode = LZ4F_blockIndependent;
  prefs.frameInfo.contentChecksumFlag = LZ4F_noContentChecksum;  // the chunk has its own CRC
  prefs.frameInfo.contentSize = content_size;
  prefs.compressionLevel = level;
  return prefs;
}

}  // namespace

Compressor::Compressor(Compression compression, int level) : compression_(compression), level_(level) {
  if (compression_ == Compression::Zstd) {
    zstd_ = ZSTD_createCCtx();
    if (zstd_ == nullptr) throw std::runtime_error("zstd: cannot create a compression context");
    if (level_ == 0) level_ = ZSTD_CLEVEL_DEFAULT;
  } else if (compression_ == Compression::Lz4) {
    if (LZ4F_isError(LZ4F_createCompressionContext(&lz4_, LZ4F_VERSION)))
      throw std::runtime_error("lz4: cannot create a compression context");
  }
}

Compressor::~Compressor() {
  if (zstd_ != nullptr) ZSTD_freeCCtx(zstd_);
  if (lz4_ != nullptr) LZ4F_freeCompressionContext(lz4_);
}

std::size_t Compressor::bound(std::size_t size) const {
  switch (compression_) {
    case Compression::None:
      return size;
    case Compression::Zstd:
      return ZSTD_compressBound(size);
    case Compression::Lz4: {
      const LZ4F_preferences_t prefs = lz4_preferences(size, level_);
      return LZ4F_compressFrameBound(size, &prefs);
    }
  }
  return size;
}

std::size_t Compressor::compress(const std::uint8_t* src, std::size_t size, std::uint8_t* dst, std::size_t capacity) {
  switch (compression_) {
    case Compression::None:
      if (capacity < size) throw std::runtime_error("compress: output buffer too small");
      if (size > 0) std::copy(src, src + size, dst);
      return size;
    case Compression::Zstd: {
      const std::size_t n = ZSTD_compressCCtx(zstd_, dst, capacity, src, size, level_);
      if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
      return n;
    }
    case Compression::Lz4: {
      const LZ4F_preferences_t prefs = lz4_preferences(size, level_);
      std::size_t pos = LZ4F_compressBegin(lz4_, dst, capacity, &prefs);
      if (LZ4F_isError(pos)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(pos));
      const std::size_t body = LZ4F_compressUpdate(lz4_, dst + pos, capacity - pos, src, size, nullptr);
      if (LZ4F_isError(body)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(body));
      pos += body;
      const std::size_t end = LZ4F_compressEnd(lz4_, dst + pos, capacity - pos, nullptr);
      if (LZ4F_isError(end)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(end));
      return pos + end;
    }
  }
  return 0;
}

Decompressor::Decompressor() = default;

Decompressor::~Decompressor() {
  if (zstd_ != nullptr) ZSTD_freeDCtx(zstd_);
  if (lz4_ != nullptr) LZ4F_freeDecompressionContext(lz4_);
}

bool Decompressor::decompress(Compression compression, const std::uint8_t* src, std::size_t src_size, std::uint8_t* dst,
                              std::size_t size, std::string* error) {
  switch (compression) {
    case Compression::None:
      if (src_size != size) {
        *error =
            "uncompressed chunk holds " + std::to_string(src_size) + " bytes, its header says " + std::to_string(size);
        return false;
      }
      if (size > 0) std::copy(src, src + size, dst);
      return true;
    case Compression::Zstd: {
      if (zstd_ == nullptr && (zstd_ = ZSTD_createDCtx()) == nullptr) {
        *error = "zstd: cannot create a decompression context";
        return false;
      }
      const std::size_t n = ZSTD_decompressDCtx(zstd_, dst, size, src, src_size);
      if (ZSTD_isError(n)) {
        *error = std::string("zstd: ") + ZSTD_getErrorName(n);
        return false;
      }
      if (n != size) {
        *error =
            "zstd data decompresses to " + std::to_string(n) + " bytes, the chunk header says " + std::to_string(size);
        return false;
      }
      return true;
    }
    case Compression::Lz4: {
      if (lz4_ == nullptr && LZ4F_isError(LZ4F_createDecompressionContext(&lz4_, LZ4F_VERSION))) {
        lz4_ = nullptr;
        *error = "lz4: cannot create a decompression context";
        return false;
      }
      LZ4F_resetDecompressionContext(lz4_);
      std::size_t in_pos = 0;
      std::size_t out_pos = 0;
      for (;;) {
        std::size_t in_n = src_size - in_pos;
        std::size_t out_n = size - out_pos;
        const std::size_t hint = LZ4F_decompress(lz4_, dst + out_pos, &out_n, src + in_pos, &in_n, nullptr);
        if (LZ4F_isError(hint)) {
          *error = std::string("lz4: ") + LZ4F_getErrorName(hint);
          return false;
        }
        in_pos += in_n;
        out_pos += out_n;
        if (hint == 0) break;  // frame complete
        if (in_n == 0 && out_n == 0) {
          *error = in_pos >= src_size ? "lz4: frame ends early"
                                      : "lz4: data decompresses to more bytes than the chunk header says";
          return false;
        }
      }
      if (out_pos != size || in_pos != src_size) {
        *error = "lz4 data decompresses to " + std::to_string(out_pos) + " bytes from " + std::to_string(in_pos) +
                 " of " + std::to_string(src_size) + " compressed bytes; the chunk header says " + std::to_string(size);
        return false;
      }
      return true;
    }
  }
  *error = "unknown compression";
  return false;
}

}  // namespace fcs::mcap::detail
