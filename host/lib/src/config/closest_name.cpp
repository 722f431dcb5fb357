#include "neatpilot/host/config/closest_name.hpp"

#include <algorithm>
#include <numeric>

namespace host {

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<std::string> closestName(std::string_view typed,
                                       const std::vector<std::string_view>& known) {
  const std::size_t allowed = std::max<std::size_t>(2, typed.size() / 4);
  std::optional<std::string> best;
  std::size_t best_distance = allowed + 1;
  for (const auto k : known) {
    const auto d = editDistance(typed, k);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(k);
    }
  }
  return best;
}

}  // namespace host
