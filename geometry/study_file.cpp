// Loading a study file: TOML parsed, --set overrides applied, each section
// read and checked (study_readers.hpp); and the differences between two
// resolved studies.
#include "geometry/study_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "geometry/study_readers.hpp"
#include "geometry/study_section.hpp"

namespace diefill {

namespace {

// Applies one override to the raw table, creating sections as needed.
void apply_override(toml::table& root, const Override& o, const std::string& file) {
  std::vector<std::string> parts;
  std::stringstream ss(o.key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw StudyError(file + ": --set " + o.key + ": the key has an empty part; write it as section.key.");
    parts.push_back(part);
  }
  if (parts.empty()) throw StudyError(file + ": --set needs a key, as in --set powder.friction=0.2.");
  toml::table* t = &root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* n = t->get(parts[i]);
    if (!n) {
      t->insert(parts[i], toml::table{});
      n = t->get(parts[i]);
    }
    if (!n->is_table()) throw StudyError(file + ": --set " + o.key + ": " + parts[i] + " is a value, not a section.");
    t = n->as_table();
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + o.value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", o.value}};  // a bare word: take it as a string
  }
  t->insert_or_assign(parts.back(), *parsed.get("v"));
}

// Every leaf of a TOML table as "a.b.c" -> its value's TOML text (arrays whole).
void flatten(const toml::table& table, const std::string& prefix, std::map<std::string, std::string>& out) {
  for (const auto& [key, node] : table) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const toml::table* sub = node.as_table()) {
      flatten(*sub, path, out);
    } else if (const auto* number = node.as_floating_point()) {
      out[path] = fmt::format("{}", number->get());  // the shortest text that reads back the same
    } else {
      std::ostringstream text;
      node.visit([&](const auto& value) { text << value; });
      out[path] = text.str();
    }
  }
}

std::map<std::string, std::string> flattened(const std::string& resolved, const char* which) {
  try {
    std::map<std::string, std::string> out;
    flatten(toml::parse(resolved), "", out);
    return out;
  } catch (const toml::parse_error& e) {
    throw StudyError(fmt::format("the {} study is not valid TOML: {}", which, e.description()));
  }
}

}  // namespace

std::vector<KeyChange> study_changes(const std::string& resolved_before, const std::string& resolved_after) {
  const auto before = flattened(resolved_before, "earlier"), after = flattened(resolved_after, "later");
  std::vector<KeyChange> changes;
  for (const auto& [key, value] : before) {
    const auto other = after.find(key);
    if (other == after.end()) {
      changes.push_back({key, value, "(none)"});
    } else if (other->second != value) {
      changes.push_back({key, value, other->second});
    }
  }
  for (const auto& [key, value] : after) {
    if (!before.count(key)) changes.push_back({key, "(none)", value});
  }
  std::sort(changes.begin(), changes.end(), [](const KeyChange& a, const KeyChange& b) { return a.key < b.key; });
  return changes;
}

Override Override::parse(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw StudyError("--set " + assignment + ": write it as section.key=value, e.g. --set powder.friction=0.2.");
  }
  return {assignment.substr(0, eq), assignment.substr(eq + 1)};
}

Study parse_study(const std::string& text, const std::filesystem::path& file, const std::vector<Override>& overrides) {
  geometry::StudyFileContext context{file.string(), {}};
  toml::table root;
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw StudyError(fmt::format("{}:{}:{}: not valid TOML: {}", file.string(), e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  std::string provenance = text;
  for (const Override& o : overrides) {
    apply_override(root, o, file.string());
    context.overridden.insert(o.key);
    provenance += "\n# --set " + o.key + "=" + o.value;
  }

  geometry::StudySection top(root, "", context);
  Study study;
  {
    geometry::StudySection s = top.section("study");
    study.name = s.text("name", file.stem().string());
    // It names the output folder out/NAME: a name, never a path out of out/.
    const bool control = std::any_of(study.name.begin(), study.name.end(),
                                     [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; });
    const bool is_name = !study.name.empty() && study.name != "." && study.name != ".." && !control &&
                         study.name.find_first_of("/\\") == std::string::npos;
    if (!is_name) {
      s.fail("name", fmt::format("the study's name \"{}\" names its output folder out/NAME, so it must be a plain name: "
                                 "no '/' or '\\', no control character, not empty, '.' or '..'", study.name));
    }
    study.description = s.text("description", "");
    s.finish();
  }
  study.die = geometry::read_die(top.section("die", true));
  study.powder = geometry::read_powder(top.section("powder", true), study.die);
  study.dem = geometry::read_dem(top.section("dem", true), study.powder, study.die);
  geometry::check_dem_against_die(study, context);
  study.cfd = geometry::read_cfd(top.section("cfd", true), study.die);
  study.compare = geometry::read_compare(top.section("compare"), study.die);
  study.metrics = geometry::read_metrics(top.section("metrics"), study.die);
  top.finish();
  geometry::check_wall_sets(study, context);
  study.source = file;
  study.text = provenance;
  return study;
}

Study load_study(const std::filesystem::path& file, const std::vector<Override>& overrides) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    throw StudyError(file.string() + ": no such study file. Give the path of a .toml study, e.g. studies/thesis-model1.toml.");
  }
  if (std::filesystem::is_directory(file, ec)) {
    throw StudyError(file.string() + ": is a folder, not a study file.");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw StudyError(file.string() + ": cannot be read (check its permissions).");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_study(buffer.str(), file, overrides);
}

std::filesystem::path default_output_dir(const Study& study) { return std::filesystem::path("out") / study.name; }

}  // namespace diefill
