#include "png.h"

// Static: the tinygltf TU of merian_tiles_io may carry its own stb_image_write.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#ifndef MERIAN_PNG_LEVEL
#define MERIAN_PNG_LEVEL 4
#endif

namespace merian::render {

std::vector<uint8_t> encode_png(const std::vector<uint8_t>& rgba, int width, int height) {
  // Few flat colours compress well at a low level; stb's default (8) costs ~3× the time.
  // Set once (thread-safe static initialisation), never concurrently.
  static const bool level_set = (stbi_write_png_compression_level = MERIAN_PNG_LEVEL, true);
  (void)level_set;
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
