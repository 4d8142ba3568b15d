// A scratch folder per test and the `soilunit` binary run in it on one
// thread, for the tests that drive the command line end to end.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace soilunit::test {

class CliFixture : public ::testing::Test {
 protected:
  /// prefix names the scratch folder: /tmp/<prefix><pid>_<test name>.
  explicit CliFixture(std::string prefix) : prefix_(std::move(prefix)) {}
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  /// Runs `soilunit arguments` (OMP_NUM_THREADS=1), its output into log.txt; the exit code, -1 if killed.
  int run(const std::string& arguments) {
    const std::string command = std::string("OMP_NUM_THREADS=1 \"") + SOILUNIT_BINARY + "\" " + arguments + " > \"" +
                                (dir_ / "log.txt").string() + "\" 2>&1";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string log() const {
    std::ifstream in(dir_ / "log.txt");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  std::string prefix_;
  std::filesystem::path dir_;
};

}  // namespace soilunit::test
