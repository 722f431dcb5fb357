// "Did you mean": the known name nearest to a mistyped one, for settings keys and flags.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace host {

/// Edit distance (insertions, deletions, substitutions) between two names.
std::size_t editDistance(std::string_view a, std::string_view b);

/// The name in `known` nearest to `typed`, when it is near enough to be a typing slip (at most
/// a quarter of its length away, and at least 2 edits allowed); none otherwise.
std::optional<std::string> closestName(std::string_view typed,
                                       const std::vector<std::string_view>& known);

}  // namespace host
