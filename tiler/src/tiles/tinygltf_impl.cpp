// The one tinygltf implementation of the project, with Draco support. Debian's
// libtinygltf.so is built without Draco (CONTRIBUTING.md "Library pitfalls"), so it is never
// linked; this TU must stay the only TINYGLTF_IMPLEMENTATION.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_ENABLE_DRACO
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define STB_IMAGE_IMPLEMENTATION
#include <tiny_gltf.h>
