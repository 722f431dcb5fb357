#include "neatpilot/report/report_page.hpp"

#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "neatpilot/fwexport/source_digest.hpp"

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

std::string base64OfHex(const std::string& hex) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) {
    bytes += static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16));
  }
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size())
      v |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<std::uint8_t>(bytes[i + 2]);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

constexpr std::string_view kScriptMarker = "/*NEATPILOT:SCRIPT*/";

// the page's one script element as the browser reads it, marker replaced by the bundle
std::string inlineScript() {
  const std::string_view html = report_assets::page_html;
  const auto marker = html.find(kScriptMarker);
  const auto open = html.rfind("<script>", marker);
  const auto close = html.find("</script>", marker);
  if (marker == std::string_view::npos || open == std::string_view::npos ||
      close == std::string_view::npos) {
    throw std::logic_error("report page template lacks its script element");
  }
  const auto start = open + std::string_view("<script>").size();
  return std::string(html.substr(start, marker - start)) + scriptSafe(report_assets::page_js) +
         std::string(
             html.substr(marker + kScriptMarker.size(), close - marker - kScriptMarker.size()));
}

void replaceOnce(std::string& page, std::string_view marker, const std::string& with) {
  const auto at = page.find(marker);
  if (at == std::string::npos) {
    throw std::logic_error("report page template lacks " + std::string(marker));
  }
  page.replace(at, marker.size(), with);
}

}  // namespace

const std::string& contentSecurityPolicy() {
  static const std::string policy =
      "default-src 'none'; script-src 'sha256-" + base64OfHex(fwexport::sha256Hex(inlineScript())) +
      "'; style-src 'unsafe-inline'; img-src data: blob:; connect-src 'self'; base-uri 'none'; "
      "form-action 'none'";
  return policy;
}

std::string renderPage(const nlohmann::json& data) {
  std::string page(report_assets::page_html);
  // the libraries' licences travel with the copy of them the page holds
  std::string notices = "<!--\nThis page includes three.js and uPlot.\n\nthree.js:\n";
  notices += std::string(report_assets::three_license) + "\nuPlot:\n" +
             std::string(report_assets::uplot_license) + "-->\n";
  replaceOnce(page, "<!doctype html>\n", "<!doctype html>\n" + notices);
  replaceOnce(page, "/*NEATPILOT:STYLE*/",
              std::string(report_assets::uplot_css) + "\n" + std::string(report_assets::page_css));
  replaceOnce(page, "/*NEATPILOT:CSP*/", contentSecurityPolicy());
  replaceOnce(page, kScriptMarker, scriptSafe(report_assets::page_js));
  // the data last: nothing in it is searched for a marker
  replaceOnce(page, "/*NEATPILOT:DATA*/",
              jsonScriptSafe(data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)));
  return page;
}

}  // namespace report
