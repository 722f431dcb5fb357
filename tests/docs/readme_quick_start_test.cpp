// The README's quick start, run line by line as a new user would (training cut short), so that
// the README cannot drift from what neatpilot does.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "run_process.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> quickStartLines() {
  std::ifstream in(fs::path(NEATPILOT_SOURCE_DIR) / "README.md");
  std::string line;
  std::vector<std::string> out;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line == "<!-- quick-start -->") inside = true;
    if (line == "<!-- /quick-start -->") break;
    if (inside && line.rfind("neatpilot ", 0) == 0) out.push_back(line.substr(0, line.find(" #")));
  }
  return out;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) {
    s.replace(p, from.size(), to);
  }
  return s;
}

// the user's relative paths, under a scratch directory; the shipped configs from the source tree
std::string place(std::string token, const fs::path& scratch) {
  token = replaceAll(token, "configs/", (fs::path(NEATPILOT_SOURCE_DIR) / "configs/").string());
  for (const char* dir : {"runs/", "exports/"}) {
    token = replaceAll(token, std::string(":") + dir, ":" + (scratch / dir).string());
    if (token.rfind(dir, 0) == 0) token = (scratch / token).string();
  }
  if (token.ends_with(".csv") || token.ends_with(".html")) token = (scratch / token).string();
  return token;
}

TEST(ReadmeQuickStart, EveryLineRuns) {
  const auto lines = quickStartLines();
  ASSERT_GE(lines.size(), 6u) << "the quick-start block between its markers is gone";
  const fs::path scratch =
      fs::temp_directory_path() / ("neatpilot_readme_" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  for (const auto& line : lines) {
    std::istringstream words(line);
    std::vector<std::string> argv{NEATPILOT_EXE};
    std::string w;
    words >> w;  // "neatpilot"
    bool episodes_value = false;
    while (words >> w) {
      argv.push_back(episodes_value ? "2" : place(w, scratch));
      episodes_value = w == "--episodes";
    }
    // short versions where they train
    if (argv[1] == "train") {
      argv.insert(argv.end(), {"--generations", "2", "--set", "neat.population_size=10", "--set",
                               "train.validation_episodes=2"});
    }
    const auto r = nptest::runProcess(argv, 300);
    EXPECT_EQ(r.exit_code, 0) << line << "\n" << r.err;
  }
  EXPECT_TRUE(fs::exists(scratch / "runs/hover1/champion.json"));
  EXPECT_GT(fs::file_size(scratch / "hover1.html"), 10000u);
  EXPECT_TRUE(fs::exists(scratch / "exports/hover1/np_net.c"));
  EXPECT_GT(fs::file_size(scratch / "flight.csv"), 1000u);
  fs::remove_all(scratch);
}

}  // namespace
