// Named exit codes (after tippecanoe's errors.hpp), clear of 124–127 and 137,
// which timeout(1) and the shell use.
#pragma once

namespace merian::exit_code {
constexpr int ok = 0;
constexpr int args = 101;     // bad command line
constexpr int read = 102;     // an input could not be opened or parsed
constexpr int encode = 110;   // a tile could not be encoded
constexpr int write = 120;    // the output could not be written
constexpr int inspect = 121;  // `inspect`: the tile does not decode
}  // namespace merian::exit_code
