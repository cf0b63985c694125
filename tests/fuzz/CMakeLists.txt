# Fuzz targets (clang with -fsanitize=fuzzer,address,undefined); scripts/fuzz builds
# and runs them for a bounded time, with the regressions found kept in regressions/.
add_executable(study_file_fuzzer study_file_fuzzer.cpp)
target_link_libraries(study_file_fuzzer PRIVATE diefill::geometry)
target_compile_options(study_file_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
target_link_options(study_file_fuzzer PRIVATE -fsanitize=fuzzer,address,undefined)
# The loader itself is instrumented too, so that the fuzzer is guided by its coverage
# and the sanitizers watch its code.
target_compile_options(diefill_geometry PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
target_link_options(study_file_fuzzer PRIVATE -fsanitize=fuzzer-no-link)
