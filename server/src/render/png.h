#pragma once
#include <cstdint>
#include <vector>

namespace merian::render {
// PNG of RGBA8 rows top-down (stb_image_write).
std::vector<uint8_t> encode_png(const std::vector<uint8_t>& rgba, int width, int height);
}  // namespace merian::render
