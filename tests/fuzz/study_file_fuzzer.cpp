// libFuzzer target: any bytes given to the study-file loader either load as a
// study or are refused with a StudyError; anything else (a crash, another
// exception, a sanitizer report) is a bug. Built with clang by scripts/fuzz.

#include <cstddef>
#include <cstdint>
#include <string>

#include "geometry/study_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const diefill::Study study = diefill::parse_study(text, "fuzz.toml");
    // A study that loads must print and load back to itself.
    const diefill::Study again = diefill::parse_study(diefill::to_toml(study), "printed.toml");
    if (!(again == study)) __builtin_trap();
  } catch (const diefill::StudyError&) {
    // refused with a message: fine
  }
  return 0;
}
