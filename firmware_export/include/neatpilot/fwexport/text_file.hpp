// Files that export and the firmware commands write: whole or not at all.
#pragma once

#include <string>

namespace fwexport {

/// Writes text through a temporary beside path and a rename, checking every step: a full disk
/// throws std::runtime_error naming the file and leaves neither a half file nor the temporary.
void writeTextFile(const std::string& path, const std::string& text);

}  // namespace fwexport
