// SPDX-License-Identifier: MIT
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "stirdem/analyze/fields.hpp"
#include "stirdem/analyze/wear_recorder.hpp"
#include "stirdem/coupling/solved_slurry.hpp"
#include "stirdem/particles/charge.hpp"
#include "stirdem/scene/scene.hpp"

namespace stirdem {

// fields/<frame>.vtr (VTK XML rectilinear grid; its axes are r, theta and z, so ParaView shows
// the cylinder unrolled) and fields/<frame>.csv, one row per cell, for each frame.
void write_fields(const std::filesystem::path& dir, const FieldRecorder& r);
// fields/fluid.vtr: a solved slurry's flow at the end of the run on its own grid (axes r, theta
// and z from the floor, as the frames'), per cell: the velocity's components u_r, u_theta, u_z
// (the means of the cell's two faces), the pressure (its hydrostatic part aside), the voidage and
// the swirl u_theta / (omega r) at the stirrer's speed omega.
void write_fluid_field(const std::filesystem::path& path, const SolvedSlurry& fluid,
                       double stirrer_speed_rad_s);
// fields/<frame>_rz.png: the r-z maps of dissipation and shear power density (averaged around
// the axis) and of the solid fraction.
void draw_field_maps(const std::filesystem::path& dir, const FieldRecorder& r);

// wear/beads.csv (each bead's rates over the window) and wear/classes.csv (by species and size
// class); the materials give the Archard volume rate where they have K and H.
void write_bead_wear(const std::filesystem::path& dir, const WearRecorder& r,
                     const ParticleStore& particles, const std::vector<Species>& species,
                     const std::vector<Material>& materials);
// surfaces/<surface>.csv and surfaces/<surface>.vtp (VTK XML polydata, the cells as polygons
// in the stirrer's frame for a stirrer surface), for each mapped surface.
void write_surface_maps(const std::filesystem::path& dir, const WearRecorder& r,
                        const std::vector<Material>& materials);
// surfaces/<surface>.png: each map unrolled (shear power density).
void draw_surface_maps(const std::filesystem::path& dir, const WearRecorder& r);

// A file name for a surface name ("pin 1" -> "pin_1").
std::string file_stem(const std::string& name);

}  // namespace stirdem
