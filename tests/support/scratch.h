// tests/support/scratch.h — scratch directories and error checks shared by the tests.
#pragma once

#include <glint/core/error.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace glint::test {

// A fresh, empty directory GLINT_TEST_TMP_DIR/<group>/<current test name> ('/' of
// parameterized names replaced by '_').
inline std::string scratch_dir(const std::string& group) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  std::filesystem::path dir = std::filesystem::path(GLINT_TEST_TMP_DIR) / group / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// The message of the glint::Error that fn throws (a test failure if it throws none).
template <class F>
std::string error_of(F fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no glint::Error thrown";
  return {};
}

}  // namespace glint::test

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "'" << (text) << "' lacks '" << (part) << "'"
