// SPDX-License-Identifier: Apache-2.0
#include "compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

namespace mpar::bag::detail {

struct Compressor::Contexts {
  ZSTD_CCtx* zstd = nullptr;
  ~Contexts() {
    if (zstd != nullptr) ZSTD_freeCCtx(zstd);
  }
};

Compressor::Compressor(Compression compression, int level, int threads)
    : compression_(compression), level_(level), ctx_(std::make_unique<Contexts>()) {
  if (compression_ == Compression::kZstd) {
    ctx_->zstd = ZSTD_createCCtx();
    ZSTD_CCtx_setParameter(ctx_->zstd, ZSTD_c_compressionLevel, level_);
    ZSTD_CCtx_setParameter(ctx_->zstd, ZSTD_c_checksumFlag, 0);
    if (threads > 0) {
      // Fails harmlessly (single-threaded) with a libzstd built without multithreading.
      ZSTD_CCtx_setParameter(ctx_->zstd, ZSTD_c_nbWorkers, threads);
      // Small jobs so that even one chunk is split across the workers.
      ZSTD_CCtx_setParameter(ctx_->zstd, ZSTD_c_jobSize, 1 << 20);
    }
  }
}

Compressor::~Compressor() = default;

Status Compressor::compress(const uint8_t* src, size_t size, std::vector<uint8_t>& out) {
  switch (compression_) {
    case Compression::kNone: out.assign(src, src + size); return {};
    case Compression::kZstd: {
      if (ctx_->zstd == nullptr) return Status::error(ErrorCode::kIo, 0, "zstd context not created");
      out.resize(ZSTD_compressBound(size));
      const size_t n = ZSTD_compress2(ctx_->zstd, out.data(), out.size(), src, size);
      if (ZSTD_isError(n) != 0u) {
        return Status::error(ErrorCode::kIo, 0, std::string("zstd: ") + ZSTD_getErrorName(n));
      }
      out.resize(n);
      return {};
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = size;
      prefs.frameInfo.blockSizeID = LZ4F_max4MB;
      out.resize(LZ4F_compressFrameBound(size, &prefs));
      const size_t n = LZ4F_compressFrame(out.data(), out.size(), src, size, &prefs);
      if (LZ4F_isError(n) != 0u) {
        return Status::error(ErrorCode::kIo, 0, std::string("lz4: ") + LZ4F_getErrorName(n));
      }
      out.resize(n);
      return {};
    }
  }
  return Status::error(ErrorCode::kInvalidArgument, 0, "unknown compression");
}

namespace {

Status decompress_lz4(const uint8_t* src, size_t size, std::vector<uint8_t>& out, uint64_t offset) {
  LZ4F_dctx* dctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION)) != 0u) {
    return Status::error(ErrorCode::kIo, offset, "lz4: cannot create decompression context");
  }
  size_t in_pos = 0;
  size_t out_pos = 0;
  Status status;
  size_t hint = 1;
  while (hint != 0) {
    size_t in_n = size - in_pos;
    size_t out_n = out.size() - out_pos;
    if (in_n == 0) {
      status = Status::error(ErrorCode::kMalformed, offset, "lz4 frame ends early (chunk records are cut)");
      break;
    }
    hint = LZ4F_decompress(dctx, out.data() + out_pos, &out_n, src + in_pos, &in_n, nullptr);
    if (LZ4F_isError(hint) != 0u) {
      status =
          Status::error(ErrorCode::kMalformed, offset, std::string("lz4 frame is corrupt: ") + LZ4F_getErrorName(hint));
      break;
    }
    in_pos += in_n;
    out_pos += out_n;
    if (hint != 0 && in_n == 0 && out_n == 0) {  // no progress: output is full
      status = Status::error(ErrorCode::kMalformed, offset,
                             "lz4 frame decompresses to more than the chunk's uncompressed_size");
      break;
    }
  }
  LZ4F_freeDecompressionContext(dctx);
  if (status.ok() && out_pos != out.size()) {
    status = Status::error(ErrorCode::kMalformed, offset,
                           "lz4 frame gives " + std::to_string(out_pos) + " bytes, chunk uncompressed_size says " +
                               std::to_string(out.size()));
  }
  return status;
}

}  // namespace

Status decompress(const std::string& compression, const uint8_t* src, size_t size, uint64_t uncompressed_size,
                  std::vector<uint8_t>& out, uint64_t offset) {
  if (compression.empty()) {
    if (size != uncompressed_size) {
      return Status::error(ErrorCode::kMalformed, offset,
                           "uncompressed chunk: records length " + std::to_string(size) +
                               " differs from uncompressed_size " + std::to_string(uncompressed_size));
    }
    out.assign(src, src + size);
    return {};
  }
  // Frames that state their content size are checked before the output buffer is allocated.
  if (compression == "zstd") {
    const unsigned long long stated = ZSTD_getFrameContentSize(src, size);
    if (stated == ZSTD_CONTENTSIZE_ERROR) {
      return Status::error(ErrorCode::kMalformed, offset, "chunk records are not a zstd frame");
    }
    if (stated != ZSTD_CONTENTSIZE_UNKNOWN && stated != uncompressed_size) {
      return Status::error(ErrorCode::kMalformed, offset,
                           "zstd frame content size " + std::to_string(stated) +
                               " differs from chunk uncompressed_size " + std::to_string(uncompressed_size));
    }
  } else if (compression == "lz4") {
    LZ4F_dctx* dctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION)) == 0u) {
      LZ4F_frameInfo_t fi{};
      size_t consumed = size;
      const size_t r = LZ4F_getFrameInfo(dctx, &fi, src, &consumed);
      LZ4F_freeDecompressionContext(dctx);
      if (LZ4F_isError(r) != 0u) {
        return Status::error(ErrorCode::kMalformed, offset,
                             std::string("chunk records are not an lz4 frame: ") + LZ4F_getErrorName(r));
      }
      if (fi.contentSize != 0 && fi.contentSize != uncompressed_size) {
        return Status::error(ErrorCode::kMalformed, offset,
                             "lz4 frame content size " + std::to_string(fi.contentSize) +
                                 " differs from chunk uncompressed_size " + std::to_string(uncompressed_size));
      }
    }
  }
  out.resize(static_cast<size_t>(uncompressed_size));
  if (compression == "zstd") {
    const size_t n = ZSTD_decompress(out.data(), out.size(), src, size);
    if (ZSTD_isError(n) != 0u) {
      return Status::error(ErrorCode::kMalformed, offset,
                           std::string("zstd frame is corrupt: ") + ZSTD_getErrorName(n));
    }
    if (n != uncompressed_size) {
      return Status::error(ErrorCode::kMalformed, offset,
                           "zstd frame gives " + std::to_string(n) + " bytes, chunk uncompressed_size says " +
                               std::to_string(uncompressed_size));
    }
    return {};
  }
  if (compression == "lz4") return decompress_lz4(src, size, out, offset);
  return Status::error(ErrorCode::kUnsupported, offset,
                       "chunk compression \"" + compression + "\" is not supported (none, zstd, lz4)");
}

}  // namespace mpar::bag::detail
