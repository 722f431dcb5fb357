// The pages that list what the code writes stay in step with it.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "neatpilot/host/pilot_file.hpp"
#include "neatpilot/host/run_directory.hpp"
#include "neatpilot/host/telemetry_csv.hpp"

namespace {

std::vector<std::string> columnsOf(const std::string& header) {
  std::vector<std::string> out;
  std::stringstream in(header);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (!name.empty() && name.back() == '\n') name.pop_back();
    out.push_back(name);
  }
  return out;
}

TEST(DocsRunDirectory, ListsEveryColumnTheCodeWrites) {
  const auto page =
      host::readFileText(std::string(NEATPILOT_SOURCE_DIR) + "/docs/run-directory.md");
  for (const auto& [file, header] :
       {std::pair{"generations.csv", host::RunDirectory::generationsHeader()},
        std::pair{"timing.csv", host::RunDirectory::timingHeader()},
        std::pair{"reflights.csv", host::RunDirectory::reflightsHeader()},
        std::pair{"telemetry", std::string(host::telemetryCsvHeader())}}) {
    const auto columns = columnsOf(header);
    EXPECT_GT(columns.size(), 2u) << file;
    for (const auto& c : columns) {
      EXPECT_NE(page.find("`" + c + "`"), std::string::npos)
          << "docs/run-directory.md does not list " << file << "'s column " << c;
    }
  }
}

}  // namespace
