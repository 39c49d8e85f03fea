// Test helper: the message of the silo::Error an expression throws.
#pragma once
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"

namespace silo::test {

// Runs `f`; returns the silo::Error message, or a marker that makes a
// HasSubstr-style assertion fail with a readable diff.
template <class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const silo::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<unexpected exception: ") + e.what() + ">";
  }
  return "<no exception>";
}

}  // namespace silo::test
