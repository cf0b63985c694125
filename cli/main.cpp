// diefill: die filling of metal powder, by DEM and by CFD, side by side.

#include <fmt/format.h>

#include <cmath>
#include <exception>
#include <optional>

#include "cli/commands.hpp"
#include "cli/data_dir.hpp"

namespace diefill::cli {

void StudyOptions::add_to(CLI::App& command) {
  command.add_option("study", file, "Study file (TOML), e.g. studies/thesis-model1.toml")->required();
  command.add_option("--set", assignments,
                     "Override one key of the study, as section.key=value (repeatable), e.g. --set powder.friction=0.2");
}

Study StudyOptions::load() const {
  std::vector<Override> overrides;
  for (const std::string& a : assignments) overrides.push_back(Override::parse(a));
  return load_study(file, overrides);
}

std::string StudyOptions::command_words() const {
  std::string words = shell_word(file);
  for (const std::string& a : assignments) words += " --set " + shell_word(a);
  return words;
}

namespace {

// `text` read whole by `parse` (std::stol, std::stod), or nothing when it is not such a number.
template <typename T, typename Parse>
std::optional<T> read_whole(const std::string& text, Parse parse) {
  try {
    std::size_t used = 0;
    const T value = parse(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

}  // namespace

CLI::Validator whole_count(int most) {
  return CLI::Validator(
      [most](std::string& text) -> std::string {
        const auto value = read_whole<long>(text, [](const std::string& t, std::size_t* used) { return std::stol(t, used); });
        if (!value || *value < 1 || *value > most) return fmt::format("must be a whole number from 1 to {}, not {}", most, text);
        return "";
      },
      fmt::format("1-{}", most));
}

CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto value = read_whole<double>(text, [](const std::string& t, std::size_t* used) { return std::stod(t, used); });
        if (!value || !std::isfinite(*value) || !(*value > 0.0)) return fmt::format("must be a number > 0, not {}", text);
        return "";
      },
      "> 0");
}

}  // namespace diefill::cli

int main(int argc, char** argv) {
  using namespace diefill::cli;
  CLI::App app{"diefill: how loose metal powder fills a die, by DEM and by CFD, side by side.\n"
               "Run 'diefill SUBCOMMAND --help' for the options of one subcommand."};
  app.require_subcommand(1);
  // The version, and where this diefill takes its plot scripts and report generator from.
  app.set_version_flag("--version", [] {
    std::string data;
    try {
      data = data_dir().string();
    } catch (const std::exception& e) {
      data = e.what();
    }
    return fmt::format("diefill {}\nplot scripts and report generator: {}", DIEFILL_VERSION, data);
  });
  const std::vector<Command> commands{add_check_command(app), add_calibrate_command(app), add_dem_command(app), add_cfd_command(app),
                                       add_compare_command(app), add_study_command(app),
                                       add_sweep_command(app), add_export_command(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (const Command& command : commands) {
      if (command.app->parsed()) return command.run();
    }
    return 2;
  } catch (const Interrupted& e) {
    fmt::print(stderr, "diefill: {}\n", e.what());
    return 130;
  } catch (const std::exception& e) {
    fmt::print(stderr, "diefill: error: {}\n", e.what());
    return 1;
  }
}
