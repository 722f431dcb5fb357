// The pages that list what the code writes stay in step with it.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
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

// the targets of the page's Markdown links, [text](target), in order
std::vector<std::string> linkTargets(const std::string& text) {
  std::vector<std::string> out;
  for (auto at = text.find("]("); at != std::string::npos; at = text.find("](", at + 2)) {
    const auto end = text.find_first_of(") \n", at + 2);
    if (end != std::string::npos && text[end] == ')')
      out.push_back(text.substr(at + 2, end - at - 2));
  }
  return out;
}

// whether the text holds a commit id: a run of 7 to 40 lowercase hex digits standing alone
bool namesACommit(const std::string& text) {
  const auto hex = [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); };
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; };
  for (std::size_t i = 0; i < text.size();) {
    if (!hex(text[i]) || (i > 0 && word(text[i - 1]))) {
      ++i;
      continue;
    }
    std::size_t j = i;
    bool digit = false, letter = false;
    while (j < text.size() && hex(text[j])) {
      (std::isdigit(static_cast<unsigned char>(text[j])) ? digit : letter) = true;
      ++j;
    }
    const auto n = j - i;
    if (n >= 7 && n <= 40 && digit && letter && (j == text.size() || !word(text[j]))) return true;
    i = j;
  }
  return false;
}

// A page moved or renamed leaves no link behind that leads nowhere.
TEST(DocsLinks, EveryRelativeLinkNamesAFileThatExists) {
  std::size_t checked = 0;
  for (const auto& page : markdownPages()) {
    for (auto target : linkTargets(host::readFileText(page.string()))) {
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
  std::size_t pages = 0;
  for (const auto& page : markdownPages()) {
    if (page.parent_path().filename() != "results") continue;
    ++pages;
    const auto text = host::readFileText(page.string());
    EXPECT_TRUE(namesACommit(text)) << page.filename() << " names no commit";
    EXPECT_NE(text.find("Machine"), std::string::npos) << page.filename() << " names no machine";
    const auto name = page.filename().string();
    const bool dated = name.size() > 8 && std::isdigit(static_cast<unsigned char>(name[0])) &&
                       name[4] == '-' && std::isdigit(static_cast<unsigned char>(name[5])) &&
                       std::isdigit(static_cast<unsigned char>(name[6]));
    EXPECT_TRUE(dated) << name << " is not dated (YYYY-MM...)";
  }
  EXPECT_GE(pages, 2u);
}

// the Slurm script the docs show is the one in configs/, which the Slurm test submits
TEST(DocsSlurm, ShowTheJobScriptTheTestSubmits) {
  const std::string root(NEATPILOT_SOURCE_DIR);
  const auto page = host::readFileText(root + "/docs/mpi-and-benches.md");
  const auto script = host::readFileText(root + "/configs/slurm/train.sbatch");
  int shown = 0;
  std::stringstream in(script);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#SBATCH", 0) != 0 && line.rfind("srun ", 0) != 0) continue;
    ++shown;
    EXPECT_NE(page.find("\n" + line + "\n"), std::string::npos)
        << "docs/mpi-and-benches.md does not show the script's line: " << line;
  }
  EXPECT_EQ(shown, 6);
}

}  // namespace
