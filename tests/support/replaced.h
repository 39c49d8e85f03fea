// A scene or file text with its first `from` replaced by `to`; the test fails when `from` is
// not there, so a broken fixture cannot pass silently.
#pragma once
#include <gtest/gtest.h>

#include <string>

namespace silo::test {

inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

}  // namespace silo::test
