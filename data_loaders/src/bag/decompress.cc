// bz2 (libbz2), lz4 frames (liblz4's LZ4F API) and zstd frames (libzstd) into a buffer of known size.
#include "bag/decompress.h"

#include <bzlib.h>
#include <fmt/format.h>
#include <lz4frame.h>
#include <zstd.h>

#include <climits>
#include <memory>

namespace pgff::loaders {

namespace {

std::vector<std::uint8_t> DecompressBz2(ByteSpan in, std::size_t size, const std::string& what) {
  if (in.size() > UINT_MAX || size > UINT_MAX) {
    throw InputError(
        fmt::format("{}: bz2 chunk of {} bytes is larger than libbz2 can take", what, in.size()));
  }
  std::vector<std::uint8_t> out(size);
  unsigned int out_size = static_cast<unsigned int>(size);
  // libbz2 takes non-const pointers but does not write the source.
  const int rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &out_size,
                                            const_cast<char*>(reinterpret_cast<const char*>(in.data())),
                                            static_cast<unsigned int>(in.size()), 0, 0);
  if (rc == BZ_OUTBUFF_FULL) {
    throw InputError(
        fmt::format("{}: bz2 data decompresses to more than the {} bytes the record says", what, size));
  }
  if (rc != BZ_OK)
    throw InputError(fmt::format("{}: corrupt or truncated bz2 data (libbz2 error {})", what, rc));
  if (out_size != size) {
    throw InputError(
        fmt::format("{}: bz2 data decompresses to {} bytes, the record says {}", what, out_size, size));
  }
  return out;
}

std::vector<std::uint8_t> DecompressLz4(ByteSpan in, std::size_t size, const std::string& what) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    throw RuntimeError("lz4: cannot create a decompression context");
  }
  std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(raw,
                                                                           &LZ4F_freeDecompressionContext);
  std::vector<std::uint8_t> out(size);
  std::size_t in_pos = 0, out_pos = 0;
  while (in_pos < in.size()) {
    std::size_t in_n = in.size() - in_pos, out_n = size - out_pos;
    const std::size_t rc =
        LZ4F_decompress(ctx.get(), out.data() + out_pos, &out_n, in.data() + in_pos, &in_n, nullptr);
    if (LZ4F_isError(rc)) {
      throw InputError(fmt::format("{}: corrupt lz4 data at compressed byte {} ({})", what, in_pos,
                                   LZ4F_getErrorName(rc)));
    }
    in_pos += in_n;
    out_pos += out_n;
    if (rc == 0) break;  // end of the frame
    if (in_n == 0 && out_n == 0) {
      throw InputError(
          fmt::format("{}: lz4 data decompresses to more than the {} bytes the record says", what, size));
    }
  }
  if (out_pos != size) {
    throw InputError(fmt::format("{}: lz4 data decompresses to {} bytes, the record says {} (truncated?)",
                                 what, out_pos, size));
  }
  return out;
}

std::vector<std::uint8_t> DecompressZstd(ByteSpan in, std::size_t size, const std::string& what) {
  std::unique_ptr<ZSTD_DStream, decltype(&ZSTD_freeDStream)> stream(ZSTD_createDStream(), &ZSTD_freeDStream);
  if (!stream) throw RuntimeError("zstd: cannot create a decompression stream");
  std::vector<std::uint8_t> out(size);
  ZSTD_inBuffer input{in.data(), in.size(), 0};
  ZSTD_outBuffer output{out.data(), out.size(), 0};
  while (input.pos < input.size) {
    const std::size_t rc = ZSTD_decompressStream(stream.get(), &output, &input);
    if (ZSTD_isError(rc)) {
      throw InputError(fmt::format("{}: corrupt zstd data at compressed byte {} ({})", what, input.pos,
                                   ZSTD_getErrorName(rc)));
    }
    if (rc == 0 && input.pos == input.size) break;
    if (output.pos == output.size && rc != 0) {
      // Either more output is coming (too much) or the frame is incomplete.
      std::uint8_t probe = 0;
      ZSTD_outBuffer extra{&probe, 1, 0};
      const std::size_t more = ZSTD_decompressStream(stream.get(), &extra, &input);
      if (!ZSTD_isError(more) && extra.pos > 0) {
        throw InputError(
            fmt::format("{}: zstd data decompresses to more than the {} bytes the record says", what, size));
      }
      break;
    }
  }
  if (output.pos != size) {
    throw InputError(fmt::format("{}: zstd data decompresses to {} bytes, the record says {} (truncated?)",
                                 what, output.pos, size));
  }
  return out;
}

}  // namespace

Compression ParseCompression(std::string_view name, const std::string& what) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "bz2") return Compression::kBz2;
  if (name == "lz4") return Compression::kLz4;
  if (name == "zstd") return Compression::kZstd;
  throw InputError(fmt::format("{}: unknown compression '{}'; expected none, bz2, lz4 or zstd", what, name));
}

std::vector<std::uint8_t> Decompress(Compression compression, ByteSpan compressed,
                                     std::size_t uncompressed_size, const std::string& what) {
  switch (compression) {
    case Compression::kNone:
      if (compressed.size() != uncompressed_size) {
        throw InputError(fmt::format("{}: uncompressed data has {} bytes, the record says {}", what,
                                     compressed.size(), uncompressed_size));
      }
      return {compressed.begin(), compressed.end()};
    case Compression::kBz2:
      return DecompressBz2(compressed, uncompressed_size, what);
    case Compression::kLz4:
      return DecompressLz4(compressed, uncompressed_size, what);
    case Compression::kZstd:
      return DecompressZstd(compressed, uncompressed_size, what);
  }
  throw InputError(fmt::format("{}: unknown compression", what));
}

std::vector<std::uint8_t> Compress(Compression compression, ByteSpan data) {
  switch (compression) {
    case Compression::kNone:
      return {data.begin(), data.end()};
    case Compression::kBz2: {
      unsigned int size = static_cast<unsigned int>(data.size() + data.size() / 100 + 600);
      std::vector<std::uint8_t> out(size);
      const int rc = BZ2_bzBuffToBuffCompress(reinterpret_cast<char*>(out.data()), &size,
                                              const_cast<char*>(reinterpret_cast<const char*>(data.data())),
                                              static_cast<unsigned int>(data.size()), 9, 0, 0);
      if (rc != BZ_OK) throw RuntimeError(fmt::format("bz2: compression failed (error {})", rc));
      out.resize(size);
      return out;
    }
    case Compression::kLz4: {
      // The frame options ROS 1's roslz4 requires (independent blocks, a content checksum, no content
      // size; block size 1 MB as rosbag writes); any LZ4 frame reader (MCAP) reads them too.
      LZ4F_preferences_t prefs = {};
      prefs.frameInfo.blockSizeID = LZ4F_max1MB;
      prefs.frameInfo.blockMode = LZ4F_blockIndependent;
      prefs.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;
      std::vector<std::uint8_t> out(LZ4F_compressFrameBound(data.size(), &prefs));
      const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), data.data(), data.size(), &prefs);
      if (LZ4F_isError(n))
        throw RuntimeError(fmt::format("lz4: compression failed ({})", LZ4F_getErrorName(n)));
      out.resize(n);
      return out;
    }
    case Compression::kZstd: {
      std::vector<std::uint8_t> out(ZSTD_compressBound(data.size()));
      const std::size_t n = ZSTD_compress(out.data(), out.size(), data.data(), data.size(), 3);
      if (ZSTD_isError(n))
        throw RuntimeError(fmt::format("zstd: compression failed ({})", ZSTD_getErrorName(n)));
      out.resize(n);
      return out;
    }
  }
  return {};
}

}  // namespace pgff::loaders
