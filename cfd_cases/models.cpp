#include "cfd_cases/models.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>
#include <tuple>

namespace diefill::cfd {

std::string case_number(double v) { return fmt::format("{:.12g}", v); }

std::string exact_number(double v) { return fmt::format("{}", v); }

std::vector<UsedConstant> used_constants(const Study& study, const std::string& model) {
  return find_model(model).constants(study);
}

const std::vector<Model>& models() {
  // One row per study model (geometry/cfd_models.hpp), each from its own file
  // in models/: a study model without its model_row does not compile.
  static const std::vector<Model> table =
      std::apply([](const auto&... model) { return std::vector<Model>{model_row(model)...}; }, CfdModelSettings{});
  return table;
}

const Model& find_model(const std::string& name) {
  for (const Model& m : models()) {
    if (m.name == name) return m;
  }
  std::vector<std::string> names;
  for (const Model& m : models()) names.push_back(m.name);
  throw std::invalid_argument(fmt::format("unknown CFD model '{}'; the models are {}.", name, fmt::join(names, ", ")));
}

}  // namespace diefill::cfd
