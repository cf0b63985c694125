# The shared die definition: study file -> validated Study, and the geometry
# every method builds on (walls, inside test, rectangles, polygon clipping,
# grid mask).
add_library(diefill_geometry
  outline.cpp
  polygon_clip.cpp
  grid.cpp
  study.cpp
  study_file.cpp
  study_section.cpp
  study_printer.cpp
  read_die.cpp
  read_powder.cpp
  read_fill_from.cpp
  initial_state.cpp
  initial_state_lammps.cpp
  initial_state_frame.cpp
  read_dem.cpp
  read_cfd.cpp
  read_drawing.cpp
  dxf_outline.cpp
  svg_outline.cpp
  svg_path_data.cpp
  svg.cpp
  surface_stl.cpp
)
add_library(diefill::geometry ALIAS diefill_geometry)
target_include_directories(diefill_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(diefill_geometry
  PUBLIC Eigen3::Eigen
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt diefill_warnings
          # a DieFill frame that powder.fill.from names (initial_state_frame.cpp)
          diefill::io
          # drawings a die outline is read from (drawing_outline.hpp)
          PkgConfig::dxflib tinyxml2::tinyxml2)
