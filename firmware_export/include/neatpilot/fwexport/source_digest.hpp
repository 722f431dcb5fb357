// SHA-256 of the generated sources: export records them, and flying an exported directory checks
// them, so an edited or swapped file is noticed before it is compiled and loaded.
#pragma once

#include <string>
#include <string_view>

namespace fwexport {

/// Lower-case hex SHA-256 of bytes.
std::string sha256Hex(std::string_view bytes);

/// SHA-256 of a file's bytes; throws std::runtime_error naming the file when it cannot be read.
std::string fileSha256Hex(const std::string& path);

}  // namespace fwexport
