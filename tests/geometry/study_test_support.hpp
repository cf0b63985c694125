#pragma once
// Helpers shared by the study-file tests: edit a valid study text, and expect
// a parse to fail with a message that starts with the file and names the key.

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "geometry/study_file.hpp"

namespace diefill::test {

// `text` with its first `from` replaced by `to` (a failure if it has none).
inline std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test text lacks: " << from;
  return text.replace(at, from.size(), to);
}

// Expects parsing to fail with a message containing every one of `parts`.
inline void expect_error(const std::string& text, std::initializer_list<std::string> parts,
                         const std::vector<Override>& overrides = {}) {
  try {
    parse_study(text, "bad.toml", overrides);
    ADD_FAILURE() << "no error; expected one mentioning " << *parts.begin();
  } catch (const StudyError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("bad.toml", 0), 0u) << "message does not start with the file: " << message;
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' missing from: " << message;
    }
  }
}

}  // namespace diefill::test
