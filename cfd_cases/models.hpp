#pragma once
// The CFD models: one table row each (name -> solver, template folder, what
// the powder is in that model and how the study's keys set it up), built from
// the study's models (geometry/cfd_models.hpp), each row by its model_row in
// models/NAME.cpp. To add a model: its struct and row in cfd_models.hpp, a
// templates/<name>/ folder, models/NAME.cpp and its model_row declared below.

#include <string>
#include <vector>

#include "cfd_cases/templates.hpp"
#include "geometry/study.hpp"

namespace diefill::cfd {

// What a model makes of a study: its own template variables and setFields
// values, and the run's time controls.
// A field's value in the powder's start cells: `full` where a cell holds the
// start solid fraction, `empty + share (full - empty)` in a row that holds a
// share of it (the top or bottom row of the column, start_fill.hpp).
struct StartValue {
  std::string field;
  double full = 1.0, empty = 0.0;
  double at(double share) const { return empty + share * (full - empty); }
};

struct ModelSetup {
  Variables variables;
  std::vector<std::string> default_values;  // setFields entries for every cell
  std::vector<StartValue> start_values;     // and for the cells of the start column
  double end_time = 0.0, write_interval = 0.0;
  double max_courant = 0.5;
  double max_delta_t = 0.01;  // s
  double powder_density = 0.0;  // kg/m^3 of the phase that stands for the powder
  // Solid fraction the powder phase starts with (0: the model does not stand
  // for the particles' mass: the heavy gas fills the whole start region). The
  // case starts its powder in a column of the start region holding the
  // particles' solid area at this fraction (start_fill.hpp), so both methods
  // fill the die with the same mass.
  double start_solid_fraction = 0.0;
  // The powder field's value in powder packed at rest (kinetic: alphaMax; 1 where
  // the field is a share of packed powder), and the solid fraction one unit of
  // the field stands for (interfoam: the bulk packing; kinetic: 1, the field is
  // the solid fraction): what compare needs to read the field as the DEM's measure.
  double packed_field_value = 1.0;
  double solid_fraction_per_unit = 1.0;
};

// A material constant a model takes: its name (the key cfd.NAME), the study's
// setting (its value unset when neither the study nor a calibration gave one)
// and the value the case uses (the setting, else its fallback).
struct UsedConstant {
  std::string name;
  const ModelConstant* setting = nullptr;
  double value = 0.0;
};

struct Model {
  std::string name;          // the study's keyword (cfd.models, --model)
  std::string solver;        // the OpenFOAM application
  std::string powder_field;  // the volume fraction field of the powder's phase
  std::string powder_velocity;  // the powder phase's velocity field
  std::string summary;
  ModelSetup (*setup)(const Study& study);
  // The material constants the model takes (none for mixing).
  std::vector<UsedConstant> (*constants)(const Study& study);
};

// Each model's row (models/NAME.cpp).
Model model_row(const InterfoamModel&);
Model model_row(const KineticModel&);
Model model_row(const MixingModel&);

const std::vector<Model>& models();

// A number as a case's dictionaries take it: 12 digits, exact for what a
// study states, without the tail of a sum (0.009000000000000001).
std::string case_number(double v);
// The shortest text that reads back as the same double: the case writer's
// numbers (setFieldsDict's start column among them), which the start refit
// (start_refit.hpp) finds again by their text.
std::string exact_number(double v);

// The constants of `model` (Model::constants), pointing into `study`.
std::vector<UsedConstant> used_constants(const Study& study, const std::string& model);
// Throws std::invalid_argument listing the known models when `name` is none.
const Model& find_model(const std::string& name);

}  // namespace diefill::cfd
