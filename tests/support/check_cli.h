// `silo check` on a packing file through the command line: exit 0 and "valid": true.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/test_util.h"

namespace silo::test {

inline void expect_valid(const std::filesystem::path& file) {
  const auto r = run_silo("check --in " + file.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["valid"].get<bool>()) << r.out;
}

}  // namespace silo::test
