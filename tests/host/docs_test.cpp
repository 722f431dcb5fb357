// The pages that list what the code writes stay in step with it.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "neatpilot/host/episode/telemetry_csv.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/host/training/run_directory.hpp"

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

std::vector<std::filesystem::path> markdownPages() {
  const std::filesystem::path root(NEATPILOT_SOURCE_DIR);
  std::vector<std::filesystem::path> pages{root / "README.md"};
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root / "docs")) {
    if (entry.is_regular_file() && entry.path().extension() == ".md") pages.push_back(entry.path());
  }
  return pages;
}

// A page moved or renamed leaves no link behind that leads nowhere.
TEST(DocsLinks, EveryRelativeLinkNamesAFileThatExists) {
  const std::regex link(R"(\]\(([^)\s]+)\))");
  std::size_t checked = 0;
  for (const auto& page : markdownPages()) {
    const auto text = host::readFileText(page.string());
    for (auto it = std::sregex_iterator(text.begin(), text.end(), link);
         it != std::sregex_iterator(); ++it) {
      std::string target = (*it)[1].str();
      if (target.rfind("http", 0) == 0 || target.rfind("mailto:", 0) == 0) continue;
      target = target.substr(0, target.find('#'));
      if (target.empty()) continue;
      ++checked;
      EXPECT_TRUE(std::filesystem::exists(page.parent_path() / target))
          << page.filename() << " links to " << target << ", which does not exist";
    }
  }
  EXPECT_GT(checked, 30u);
}

// A dated measurement is worth as much as knowing what was measured, and where.
TEST(DocsResults, EveryPageNamesItsCommitAndMachine) {
  const std::regex commit(R"(\b[0-9a-f]{7,40}\b)");
  std::size_t pages = 0;
  for (const auto& page : markdownPages()) {
    if (page.parent_path().filename() != "results") continue;
    ++pages;
    const auto text = host::readFileText(page.string());
    EXPECT_TRUE(std::regex_search(text, commit)) << page.filename() << " names no commit";
    EXPECT_NE(text.find("Machine"), std::string::npos) << page.filename() << " names no machine";
    EXPECT_TRUE(std::regex_search(page.filename().string(), std::regex(R"(^\d{4}-\d{2})")))
        << page.filename() << " is not dated";
  }
  EXPECT_GE(pages, 2u);
}

}  // namespace
