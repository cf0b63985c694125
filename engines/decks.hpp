#pragma once
// The input decks of an exported study: the text of each file the export
// writes into its folder (engines/export.hpp), per engine.

#include <string>
#include <vector>

#include "engines/engine_study.hpp"
#include "engines/lammps_blocks.hpp"
#include "engines/manifest.hpp"

namespace diefill::engines {

struct DeckFile {
  std::string name;  // relative to the export folder
  std::string text;
  bool executable = false;
};

struct Deck {
  std::vector<DeckFile> files;
  std::vector<WallFix> walls;  // the deck's wall fixes and the outline edges each carries
};

// The LAMMPS deck (in.diefill, data.diefill): pair_style granular, the die's
// walls as blocks (lammps_blocks.hpp). Throws std::runtime_error for what it
// cannot represent (a slanted wall, hertz_mindlin, a restitution the Tsuji
// damping cannot give).
Deck lammps_deck(const EngineStudy& study, const geometry::Outline& outline);

// The LIGGGHTS deck (in.diefill, data.diefill, die.stl): gran model
// hooke/stiffness or hertz, the die's walls a surface mesh. Throws for a
// periodic 3D die (LIGGGHTS 3.8's mesh walls fail in a periodic box).
Deck liggghts_deck(const EngineStudy& study, const geometry::Outline& outline);

// Tsuji's restitution polynomial as LAMMPS's `damping tsuji` evaluates it (the
// damping coefficient alpha of eta_n = alpha sqrt(m_eff k_n) for a restitution
// e), and its inverse on [0, 1].
double tsuji_alpha(double e);
double tsuji_restitution_for_alpha(double alpha);

}  // namespace diefill::engines
