#pragma once
// The comparison's output, out/STUDY/compare/MODEL/: compare.h5 (grid, mask,
// every field, the metrics, provenance), compare.vti (ParaView), metrics.json
// and profiles.csv. Each written whole under a temporary name.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "compare/metrics.hpp"
#include "compare/rest.hpp"

namespace diefill::compare {

// What was compared: the inputs, their times, and the state each method was in.
struct Provenance {
  std::string study_name, study_text, model;
  std::filesystem::path dem_frame, cfd_case;
  // Which DEM the result is ("DieFill", "LAMMPS", "LIGGGHTS") and the folder it was read from.
  std::string dem_source = "DieFill";
  std::filesystem::path dem_source_dir;
  double dem_time = 0.0, cfd_time = 0.0;
  MethodRest dem_rest, cfd_rest;
  // The powder each run started with (2D: kg per metre of thickness; 3D: kg):
  // the DEM's first frame; the CFD mesh's cells at time 0 (alpha x density x
  // volume: cfd_mass.hpp), 0 where the case is not the powder's (the heavy
  // gas) or not DieFill's; and the start fill as the case was planned
  // (diefill-case.json: the cells counted, which castellation may thin).
  double dem_start_mass = 0.0, cfd_start_mass = 0.0, cfd_planned_start_mass = 0.0;
  // The DEM's powder that had left through open edges by the compared frame.
  double dem_mass_departed = 0.0;
  // The powder in the die at the compared times: the DEM frame's particles,
  // the CFD mesh's cells (start less this is what left through open patches).
  double dem_mass = 0.0, cfd_mass = 0.0;
  // The study as resolved (to_toml): the outline's corners even where the
  // study file reads them from a drawing, for the plots.
  std::string study_resolved;
};

nlohmann::json metrics_json(const Metrics& metrics, const Provenance& provenance, const GridFields& fields);

// The fields as cell data of a VTK image (ParaView), written whole.
void write_vti(const std::filesystem::path& path, const GridFields& fields);

void write_compare_outputs(const std::filesystem::path& dir, const GridFields& fields, const Metrics& metrics,
                           const Provenance& provenance);

}  // namespace diefill::compare
