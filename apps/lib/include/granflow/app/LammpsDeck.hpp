#pragma once
// A DEM state as a LAMMPS run of the same model, for throughput comparisons on one state
// (docs/physics.md §2: "compare on the same state"). LAMMPS is never needed by granflow; where
// `lmp` is on PATH, `granflow bench dem --lammps` runs these decks beside the engine.
//
// The deck: units lj (m, d, g of a sphere of diameter 1), atom_style sphere with each atom's
// mass, pair gran/hooke/history (k_n, k_t, mu as set, no tangential damping), the base frozen
// (fix freeze: m_eff against it is the moving mass, as here), tilted gravity, nve/sphere for
// spheres and rigid/small for rods (molecule = rod, intra-rod pairs excluded). LAMMPS's
// damping is m_eff gamma_n v_n with one gamma_n, set to give e for a pair of unit spheres;
// the per-pair restitution form here differs only for unequal pairs, not in cost.
#include <optional>
#include <string>

#include "granflow/dem/DemEngine.hpp"

namespace granflow::app {

struct LammpsDeck {
  std::string data;   ///< read_data file
  std::string input;  ///< input script; reads "chute.data" from its working directory
};

/// `steps` steps from the state of `engine`, with a neighbour skin of `skin` (d) and
/// `newton` pair setting on or off.
LammpsDeck lammpsChuteDeck(const dem::DemEngine& engine, long steps, double skin, bool newton);

/// Seconds of the timed loop in a LAMMPS log ("Loop time of T on P procs for N steps ..."),
/// the last such line; nullopt if there is none.
std::optional<double> lammpsLoopSeconds(const std::string& log);

}  // namespace granflow::app
