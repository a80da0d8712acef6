// glTF 2.0 enum values the writers use (glTF 2.0 spec, 5.1 accessor.componentType,
// 5.11 bufferView.target, 5.24 mesh.primitive.mode; the numbers are OpenGL's).
#pragma once

namespace merian::gltf_enum {
constexpr int component_i8 = 5120;                   // BYTE
constexpr int component_u8 = 5121;                   // UNSIGNED_BYTE
constexpr int component_u16 = 5123;                  // UNSIGNED_SHORT
constexpr int component_u32 = 5125;                  // UNSIGNED_INT
constexpr int component_f32 = 5126;                  // FLOAT
constexpr int target_element_array_buffer = 34963;   // ELEMENT_ARRAY_BUFFER
constexpr int mode_triangles = 4;                    // TRIANGLES
}  // namespace merian::gltf_enum
