#pragma once
// Reading and writing study files. Every key is checked on load: a bad file
// gets one StudyError naming the file, the line, the key, the value and what
// is allowed.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/study.hpp"

namespace diefill {

struct StudyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One `--set section.key=value` override, applied to the file's keys before
// validation. The value is read as a TOML value (`0.2`, `[1, 2]`, `"a"`); a
// bare word that is no TOML value is taken as a string.
struct Override {
  std::string key;
  std::string value;
  // Parses "section.key=value"; throws StudyError when there is no '='.
  static Override parse(const std::string& assignment);
};

Study load_study(const std::filesystem::path& file, const std::vector<Override>& overrides = {});
// Same, from text already in memory; `file` is only used in messages.
Study parse_study(const std::string& text, const std::filesystem::path& file,
                  const std::vector<Override>& overrides = {});

// The fully resolved study (defaults filled in) as TOML that loads back to the
// same Study.
std::string to_toml(const Study& study);

// out/NAME, under the working folder: where a study's outputs go unless a
// command is given another folder (diefill study --out).
std::filesystem::path default_output_dir(const Study& study);

// One key whose value differs between two resolved studies (to_toml's text).
struct KeyChange {
  std::string key;            // "powder.friction"
  std::string before, after;  // TOML values; "(none)" where one study lacks the key
};
// Every differing key, in key order. Throws StudyError when a text is no TOML.
std::vector<KeyChange> study_changes(const std::string& resolved_before, const std::string& resolved_after);

}  // namespace diefill
