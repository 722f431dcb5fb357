// The report page: one HTML file with its styles, scripts (three.js and uPlot bundled with the
// page's own code at build time) and data inside, so that it opens from disk with no network.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace report {

/// The whole page for the data of reportJson().
std::string renderPage(const nlohmann::json& data);

}  // namespace report
