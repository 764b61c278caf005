#pragma once
// A per-process directory under $TMPDIR for a test file's output, removed when the test
// program ends unless SLIDER_KEEP_TEST_DIRS is set (to look at the plots and reports).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

namespace slider::ground_station::testing {

// `tag` names the test file ("gs_report_test"); the directory is <tmp>/<tag>_<pid>.
inline std::filesystem::path testBaseDir(const std::string& tag) {
  class CleanUp : public ::testing::Environment {
   public:
    explicit CleanUp(std::filesystem::path d) : dir_(std::move(d)) {}
    void TearDown() override {
      std::error_code ec;
      if (std::getenv("SLIDER_KEEP_TEST_DIRS") == nullptr) std::filesystem::remove_all(dir_, ec);
    }

   private:
    std::filesystem::path dir_;
  };
  const std::filesystem::path d = std::filesystem::temp_directory_path() / (tag + "_" + std::to_string(::getpid()));
  static_cast<void>(::testing::AddGlobalTestEnvironment(new CleanUp(d)));
  return d;
}

}  // namespace slider::ground_station::testing
