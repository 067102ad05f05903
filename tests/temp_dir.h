// A fresh temporary folder per test, `<prefix><suite>-<test>-<pid>` under the system's temporary directory,
// removed afterwards, and files written into it. Shared by every test that touches the file system.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace fs = std::filesystem;

namespace stochspec {

class TempDirTest : public ::testing::Test {
 protected:
  explicit TempDirTest(std::string prefix = "stochspec-test-") : prefix_(std::move(prefix)) {}

  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (prefix_ + info->test_suite_name() + "-" + info->name() + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `bytes` (as they are) to `name` in the test folder.
  fs::path write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }

  fs::path dir_;

 private:
  std::string prefix_;
};

}  // namespace stochspec
