include(GoogleTest)
add_subdirectory(geometry)
add_subdirectory(dem)
add_subdirectory(cli)
