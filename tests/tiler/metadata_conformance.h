// The EXT_structural_metadata binary layout of a .glb checked against the spec,
// byte by byte (glTF EXT_structural_metadata and the 3D Metadata Specification,
// "Binary Table Format"): the checks the official 3d-tiles-validator makes, so
// that tests catch what gltf-validator does not look at.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace merian::test {

// Every violation found in the .glb's property tables, one message each naming
// the table, property and rule; empty when the layout conforms. Besides the
// spec it holds merian's own rules (docs/tile-format.md): property buffer views
// 8-byte aligned, and every optional property with both a noData and a default
// so that every client reads a missing value the same way.
std::vector<std::string> check_structural_metadata(const std::vector<uint8_t>& glb);

}  // namespace merian::test
