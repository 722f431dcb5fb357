#include "neatpilot/report/report_page.hpp"

#include <stdexcept>
#include <string_view>

namespace report_assets {
extern const std::string_view page_html, page_css, uplot_css, page_js, three_license, uplot_license;
}

namespace report {
namespace {

// the bundled code inside a <script> element must not hold "</" (the browser would end the
// element there); in the code's strings and regular expressions "<\/" means the same
std::string scriptSafe(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 64);
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

// JSON inside a <script> element with no '<' at all: "\u003c" is the same character to the
// parser, and neither "</script" nor "<!--" can then change how the browser reads the element
std::string jsonScriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size() + 64);
  for (const char c : json) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

void replaceOnce(std::string& page, std::string_view marker, const std::string& with) {
  const auto at = page.find(marker);
  if (at == std::string::npos) {
    throw std::logic_error("report page template lacks " + std::string(marker));
  }
  page.replace(at, marker.size(), with);
}

}  // namespace

std::string renderPage(const nlohmann::json& data) {
  std::string page(report_assets::page_html);
  // the libraries' licences travel with the copy of them the page holds
  std::string notices = "<!--\nThis page includes three.js and uPlot.\n\nthree.js:\n";
  notices += std::string(report_assets::three_license) + "\nuPlot:\n" +
             std::string(report_assets::uplot_license) + "-->\n";
  replaceOnce(page, "<!doctype html>\n", "<!doctype html>\n" + notices);
  replaceOnce(page, "/*NEATPILOT:STYLE*/",
              std::string(report_assets::uplot_css) + "\n" + std::string(report_assets::page_css));
  replaceOnce(page, "/*NEATPILOT:SCRIPT*/", scriptSafe(report_assets::page_js));
  // the data last: nothing in it is searched for a marker
  replaceOnce(page, "/*NEATPILOT:DATA*/",
              jsonScriptSafe(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)));
  return page;
}

}  // namespace report
