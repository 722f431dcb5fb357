// The report page: one HTML file with its styles, scripts (three.js and uPlot bundled with the
// page's own code at build time) and data inside, so that it opens from disk with no network.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace report {

/// The page's Content-Security-Policy: its one script by hash and nothing else, so that markup
/// that reaches the page from a run's names or settings cannot run (no inline handlers), and no
/// requests but to the page's own origin. The page carries it; the live server sends it too.
const std::string& contentSecurityPolicy();

/// The whole page for the data of reportJson().
std::string renderPage(const nlohmann::json& data);

}  // namespace report
