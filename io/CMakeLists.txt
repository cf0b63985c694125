# File helpers every pipeline uses: atomic writes and a small HDF5 layer.
add_library(diefill_io
  atomic_write.cpp
  output_folder.cpp
  machine.cpp
  duration_text.cpp
  stop_request.cpp
  hdf5.cpp
)
add_library(diefill::io ALIAS diefill_io)
target_include_directories(diefill_io PUBLIC ${PROJECT_SOURCE_DIR})
# HDF5_C_INCLUDE_DIRS / HDF5_C_LIBRARIES: the serial HDF5 (see the top CMakeLists.txt).
target_include_directories(diefill_io SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(diefill_io PUBLIC ${HDF5_C_LIBRARIES} PRIVATE fmt::fmt diefill_warnings)
target_compile_definitions(diefill_io PUBLIC ${HDF5_C_DEFINITIONS})
