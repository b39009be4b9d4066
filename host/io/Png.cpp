#include "host/io/Png.hpp"

#include <zlib.h>

#include <fstream>

#include "host/common/Error.hpp"
#include "host/io/AtomicFile.hpp"

namespace grainlab {
namespace io {

RgbImage::RgbImage(int w, int h, uint8_t r, uint8_t g, uint8_t b) : width(w), height(h) {
  require(w > 0 && h > 0, "image size must be positive, got ", w, "x", h);
  rgb.resize(3 * static_cast<size_t>(w) * h);
  for (size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = r;
    rgb[i + 1] = g;
    rgb[i + 2] = b;
  }
}

namespace {
void put_u32(std::vector<uint8_t>& out, uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<uint8_t>(v >> s));
}
void put_chunk(std::vector<uint8_t>& out, const char* type, const std::vector<uint8_t>& data) {
  put_u32(out, static_cast<uint32_t>(data.size()));
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  const uLong crc = crc32(0L, out.data() + start, static_cast<uInt>(out.size() - start));
  put_u32(out, static_cast<uint32_t>(crc));
}
}  // namespace

std::vector<uint8_t> encode_png(const RgbImage& img) {
  require(img.width > 0 && img.height > 0 && img.rgb.size() == 3 * size_t(img.width) * img.height,
          "encode_png: inconsistent image");
  std::vector<uint8_t> raw;
  raw.reserve((3 * size_t(img.width) + 1) * img.height);
  for (int y = 0; y < img.height; ++y) {
    raw.push_back(0);  // filter: none
    const uint8_t* row = &img.rgb[3 * size_t(y) * img.width];
    raw.insert(raw.end(), row, row + 3 * size_t(img.width));
  }
  uLongf zlen = compressBound(static_cast<uLong>(raw.size()));
  std::vector<uint8_t> z(zlen);
  require(compress2(z.data(), &zlen, raw.data(), static_cast<uLong>(raw.size()), 6) == Z_OK,
          "encode_png: zlib compression failed");
  z.resize(zlen);

  std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<uint8_t> ihdr;
  put_u32(ihdr, static_cast<uint32_t>(img.width));
  put_u32(ihdr, static_cast<uint32_t>(img.height));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8 bit, RGB, deflate, adaptive filter, no interlace
  put_chunk(out, "IHDR", ihdr);
  put_chunk(out, "IDAT", z);
  put_chunk(out, "IEND", {});
  return out;
}

void write_png(const std::string& path, const RgbImage& img) {
  const std::vector<uint8_t> bytes = encode_png(img);
  write_text_file_atomic(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace io
}  // namespace grainlab
