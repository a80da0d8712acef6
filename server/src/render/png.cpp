#include "png.h"

#include <cstdlib>

#include <zlib.h>

namespace {

// stb_image_write's own deflate is slow (≈ 60 ms for a 512² thumbnail); zlib at
// level 3 makes the same kind of stream in a fraction of that. Memory must come
// from malloc: stb frees it with STBIW_FREE (free).
unsigned char* zlib_compress(unsigned char* data, int len, int* out_len, int /*quality*/) {
  uLongf size = compressBound(uLong(len));
  auto* out = static_cast<unsigned char*>(std::malloc(size));
  if (!out) return nullptr;
  if (compress2(out, &size, data, uLong(len), 3) != Z_OK) {
    std::free(out);
    return nullptr;
  }
  *out_len = int(size);
  return out;
}

}  // namespace

// Static: the tinygltf TU of merian_tiles_io may carry its own stb_image_write.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBIW_ZLIB_COMPRESS zlib_compress
#include <stb_image_write.h>

namespace merian::render {

std::vector<uint8_t> encode_png(const std::vector<uint8_t>& rgba, int width, int height) {
  std::vector<uint8_t> out;
  stbi_write_png_to_func(
      [](void* ctx, void* data, int size) {
        auto* v = static_cast<std::vector<uint8_t>*>(ctx);
        v->insert(v->end(), static_cast<uint8_t*>(data), static_cast<uint8_t*>(data) + size);
      },
      &out, width, height, 4, rgba.data(), width * 4);
  return out;
}

}  // namespace merian::render
