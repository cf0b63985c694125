#pragma once
// Checked reading of one table of a study file. Every key is looked up through
// a StudySection, which remembers the keys it was asked for, so that finish()
// rejects the ones it was not (a typo must not be ignored), and every failure
// is one StudyError naming the file, the line, the key, the value and what is
// allowed. The section readers (study_readers.hpp) are built on it.

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "geometry/box.hpp"
#include "geometry/study_file.hpp"

namespace diefill::geometry {

// What every section of one file shares: the file's name for messages, and
// the dotted keys that came from --set rather than from the file.
struct StudyFileContext {
  std::string file;
  std::set<std::string> overridden;
};

// The shortest text of a TOML value as the user wrote it, on one line and cut
// to 60 characters (the line number points at the rest).
std::string node_text(const toml::node& node);
// Levenshtein distance, for "did you mean" hints.
std::size_t edit_distance(const std::string& a, const std::string& b);

// Range checks the readers share.
inline bool positive(double v) { return v > 0.0; }
inline bool non_negative(double v) { return v >= 0.0; }

class StudySection {
 public:
  // `path`: the section's dotted name ("dem.end"; empty for the top level).
  StudySection(const toml::table& table, std::string path, const StudyFileContext& context)
      : table_(table), path_(std::move(path)), context_(context) {}

  std::string key_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  // "file:line:column" of a node, or where an override came from.
  std::string where(const toml::node* node, const std::string& key) const;

  // Failures, each a StudyError: about one key (its value quoted), the whole
  // section, or a required key that is absent (a near-miss spelling named first).
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  [[noreturn]] void fail_section(const std::string& what) const;
  [[noreturn]] void fail_missing(const std::string& key, const std::string& allowed) const;

  // The key's node, or null; either way the key is known from now on.
  const toml::node* find(const std::string& key);
  bool has(const std::string& key) { return find(key) != nullptr; }

  // Typed values. `fallback` is what an absent key reads as; none: the key is
  // required. `allowed` says in words what the check accepts.
  using Check = std::function<bool(double)>;
  double number(const std::string& key, std::optional<double> fallback, const Check& ok, const std::string& allowed);
  // A whole number in [min, max]; one written as a float (1e3, 200.0) is that number.
  long integer(const std::string& key, std::optional<long> fallback, long min, long max, const std::string& allowed);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, std::optional<std::string> fallback);
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  // A point written as [x, y], in metres.
  Vec2 point(const toml::node& node, const std::string& key, const std::string& what) const;
  // A vector [x, y] in the unit given (a velocity, an amplitude, a direction).
  Vec2 vector(const toml::node& node, const std::string& key, const std::string& unit) const;
  const toml::array& array(const std::string& key);
  // A box written as { min = [x, y], max = [x, y] }, of positive size.
  Box box(const std::string& key, const std::string& what);
  Box box_from(const toml::node& node, const std::string& key, const std::string& what) const;
  // A sub-table; an absent one reads as empty (every key takes its fallback)
  // unless it is required.
  StudySection section(const std::string& key, bool required = false);

  // Rejects any key that was never asked for, with the keys this section allows.
  void finish() const;

  const toml::table& table() const { return table_; }
  const StudyFileContext& context() const { return context_; }

 private:
  const toml::table& table_;
  std::string path_;
  const StudyFileContext& context_;
  std::vector<std::string> known_;
};

}  // namespace diefill::geometry
