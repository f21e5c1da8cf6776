// The product speaks to its users: no development-history narrative in the code, its
// comments or its docs. How a piece of work was built (which sitting, whose branch, A/B
// numbers of internal commits) belongs in commit messages, where git keeps it. This test
// reads every tracked-looking source and documentation file under the source tree and
// fails, naming file and line, on the words such narrative uses.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

bool isProductFile(const fs::path& path) {
  static const std::vector<std::string> kExtensions = {".cpp", ".h",  ".in", ".py", ".sh", ".md",
                                                       ".txt", ".cmake", ".json", ".html"};
  const std::string extension = path.extension().string();
  for (const std::string& known : kExtensions) {
    if (extension == known) return true;
  }
  return path.filename() == "run";  // .ci/run
}

bool isSkippedDirectory(const fs::path& path) {
  const std::string name = path.filename().string();
  return name == ".git" || name.rfind("build", 0) == 0 || name == "corpus" || name == "__pycache__";
}

// The phrases, assembled so that this file does not contain them itself.
std::regex historyWords() {
  const std::string session = std::string("sess") + "ion";
  return std::regex("\\b" + session + "s? [0-9]+|\\b(this|earlier|previous|last|next) " + session +
                        "\\b|\\bthe " + "lead\\b",
                    std::regex::icase);
}

std::vector<std::string> findHistoryWords(const fs::path& root) {
  const std::regex words = historyWords();
  std::vector<std::string> hits;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_directory()) {
      if (isSkippedDirectory(it->path())) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || !isProductFile(it->path())) continue;
    std::ifstream file(it->path());
    std::string line;
    for (int number = 1; std::getline(file, line); ++number) {
      if (std::regex_search(line, words)) {
        hits.push_back(fs::relative(it->path(), root).string() + ":" + std::to_string(number) + ": " + line);
      }
    }
  }
  return hits;
}

TEST(HistoryWords, TheProductHasNoDevelopmentNarrative) {
  const std::vector<std::string> hits = findHistoryWords(FFRASTER_SOURCE_DIR);
  std::string listing;
  for (const std::string& hit : hits) listing += hit + "\n";
  EXPECT_TRUE(hits.empty()) << "development-history words (keep them in commit messages):\n" << listing;
}

TEST(HistoryWords, TheSearchFindsThePhrases) {
  const std::regex words = historyWords();
  const std::string session = std::string("Sess") + "ion";
  EXPECT_TRUE(std::regex_search(session + " 12 made it faster", words));
  EXPECT_TRUE(std::regex_search("measured by the " + std::string("lead"), words));
  EXPECT_TRUE(std::regex_search("not verified this " + session, words));
  EXPECT_FALSE(std::regex_search("a tmux " + session + " and its panes", words));
  EXPECT_FALSE(std::regex_search("the leading edge", words));
}

}  // namespace
