#pragma once
// A path in the temporary directory that belongs to the running test alone: ctest runs tests in
// parallel (-j), and several build trees may run the same suite at once, so a fixed name
// (/tmp/wearsim_test_x.state) lets one test remove or overwrite another's file. The name holds
// the test's suite and name, the process id and the caller's stem.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace wearsim_test {

inline std::filesystem::path temp_path(const std::string& stem) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string who = info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
    for (char& c : who)
        if (c == '/') c = '_';  // parameterised tests' names hold '/'
    return std::filesystem::temp_directory_path() /
           ("wearsim_" + who + "_" + std::to_string(::getpid()) + "_" + stem);
}

}  // namespace wearsim_test
