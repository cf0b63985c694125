#pragma once
// The readers of a study file's sections, one a section (read_die.cpp,
// read_powder.cpp, read_dem.cpp, read_cfd.cpp), and the checks across
// sections. Each reader starts from its struct's defaults (geometry/study.hpp,
// where every default is written once) and takes a key's fallback from there,
// and ends with finish(), so that an unknown key is refused.

#include <optional>
#include <string>
#include <vector>

#include "geometry/study.hpp"
#include "geometry/study_section.hpp"

namespace diefill::geometry {

Die read_die(StudySection die);
// A die outline read from a drawing (read_drawing.cpp, drawing_outline.hpp).
struct DrawnOutline {
  std::vector<Vec2> corners;  // each once, in the drawing's order, in metres
  std::string source;         // "<path id="die"> (line 4) of dies/die.svg", for messages
  // The message for an outline that Outline refuses (`what`: OutlineError's).
  std::string invalid_outline(const std::string& what) const;
};
// [die] drawing = { file, units, layer | id }, where the die gives it instead
// of outline (exactly one of them is allowed); none where it lists corners.
std::optional<DrawnOutline> read_die_drawing(StudySection& die);
// A prescribed motion, `key` = { kind = ..., ... } (geometry/motion.hpp); only
// the keys of its kind are allowed. Absent: no motion.
Motion read_motion(StudySection& parent, const std::string& key);
// [dem.walls.NAME]: sets of walls with a motion, appearing and vanishing at given times.
std::vector<WallSet> read_wall_sets(StudySection walls);
Powder read_powder(StudySection powder, const Die& die);
// powder.fill.from (read_fill_from.cpp): the file's particles into `fill`,
// checked against the die and the powder; with from alone and no region, the
// box around them is the fill region.
void read_fill_from(StudySection& fill, const Die& die, const Powder& powder, Fill& into);
DemSettings read_dem(StudySection dem, const Powder& powder, const Die& die);
CfdSettings read_cfd(StudySection cfd, const Die& die);
CompareSettings read_compare(StudySection compare, const Die& die);
FillMetrics read_metrics(StudySection metrics, const Die& die);

// What the [dem] section names must exist in the die and the fill.
void check_dem_against_die(const Study& study, const StudyFileContext& context);
// Wall sets at rest lie within the outline's bounding box (a unit slip, mm
// for m, would put them far outside the die).
void check_wall_sets(const Study& study, const StudyFileContext& context);

}  // namespace diefill::geometry
