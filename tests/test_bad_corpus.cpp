// The bad-input corpus (tests/cli/bad/, its README.md) covers every scene key: each key of
// scene_keys() is the key of at least one case, named by a "# key: KEY" line of the case's
// header (check_bad_corpus.py checks that the message really names it). The cases themselves
// run as the CTest tests cli.bad.<name>.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "wearsim/scene_file.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(WEARSIM_SOURCE_DIR) / "tests" / "cli" / "bad";

bool is_case(const fs::path& p) {
    const std::string ext = p.extension().string();
    return ext == ".toml" || ext == ".args" || ext == ".csv";
}

// The value of each "# key: KEY" line of a case's header (its leading lines that start with '#').
std::vector<std::string> keys_of(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::vector<std::string> keys;
    const std::string field = "# key: ";
    for (std::string line; std::getline(in, line) && line.starts_with("#");) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.starts_with(field)) {
            std::string key = line.substr(field.size());
            while (!key.empty() && (key.back() == ' ' || key.back() == '\t')) key.pop_back();
            keys.push_back(key);
        }
    }
    return keys;
}

TEST(BadCorpus, EverySceneKeyHasACase) {
    ASSERT_TRUE(fs::is_directory(kCorpus)) << kCorpus;
    std::map<std::string, std::vector<std::string>> cases_of;  // key -> case files
    std::size_t cases = 0;
    for (const fs::directory_entry& e : fs::directory_iterator(kCorpus)) {
        if (!e.is_regular_file() || !is_case(e.path())) continue;
        ++cases;
        for (const std::string& key : keys_of(e.path())) cases_of[key].push_back(e.path().filename().string());
    }
    EXPECT_GE(cases, 60u) << "the corpus holds only " << cases << " cases (.toml, .args, .csv)";
    for (const std::string& key : wearsim::scene_keys())
        EXPECT_TRUE(cases_of.count(key))
            << key << " has no case in tests/cli/bad/: add a file whose header says \"# key: " << key
            << "\" (tests/cli/bad/README.md)";
}

}  // namespace
