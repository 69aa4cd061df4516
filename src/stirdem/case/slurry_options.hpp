// SPDX-License-Identifier: MIT
#pragma once

// Reading the [slurry] table of scene and mill cases (its keys: case_schema.cpp): what the slurry
// is (given, or mixed from its recipe), how it is assumed to move, and which of its forces act.

#include <optional>
#include <string>
#include <vector>

#include "stirdem/case/case_schema.hpp"
#include "stirdem/case/option_table.hpp"
#include "stirdem/dynamics/slurry.hpp"
#include "stirdem/geometry/shape.hpp"
#include "stirdem/geometry/stirred_mill.hpp"

namespace stirdem {

// A case's slurry as read: the settings the engine takes and, where it was mixed, its recipe's
// properties (for the check's report).
struct CaseSlurry {
  SlurrySettings settings;
  std::optional<SlurryProperties> mixed;
};

// A swirl table (flow = "table"): columns r_m, z_m, u_theta_m_s, every radius with every
// height once; InputError naming the file and line otherwise.
SwirlTable read_swirl_table(const std::string& path);

// The slurry of `table` (read from [slurry]); `flow_group` is the group whose speed a turning
// flow follows (a mill's stirrer; a scene names it), `r_min`/`r_max` the smallest and largest
// particle radius (for the defaults of the films and the voidage cells), `case_source` the
// case file (a flow table's path is relative to it).
CaseSlurry read_slurry(const OptionValues& table, const std::vector<ShapeGroup>& groups,
                       int flow_group, double r_min_m, double r_max_m,
                       const std::string& case_source);

// Refuses films too stiff for the explicit step: against a wall (the stiffest case: R* = R,
// m* = m), the film's c = 6 pi mu R^2 / h at the roughness gap must keep c dt / m <= 0.5 for
// the bead of the least density x radius, `min_density_radius` (kg/m2).
void check_film_step(const OptionValues& table, const SlurrySettings& s, double time_step_s,
                     double min_density_radius_kg_m2);

// A solved flow's grid in the chamber of `mill` (vertical): from the shaft to the wall, up to
// the level the slurry's volume and the beads' (`beads_volume_m3`) fill; its cells, kernel and
// coupling interval from the table or the beads' diameters and the run's step. InputError
// naming the key: a horizontal chamber, no volume, a level above the chamber, a grid too coarse
// for the stirrer, a kernel or an interval that SolvedSlurry::check refuses.
void solved_flow_grid(const OptionValues& t, const StirredMill& mill, double beads_volume_m3,
                      double d_min_m, double d_max_m, double time_step_s,
                      const std::optional<SlurryProperties>& mixed, SlurrySettings& s);

// The check's lines about it.
std::string describe_slurry(const CaseSlurry& s);

}  // namespace stirdem
