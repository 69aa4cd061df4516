// SPDX-License-Identifier: MIT
// A run on two threads killed with SIGKILL and resumed ends bitwise equal to a run that was
// never stopped, dry, wet and with the solved slurry (resume_test.cpp has the rest, on one thread).
// A test executable of its own, so that CTest gives it both cores.

#include <gtest/gtest.h>

#include "support/resume.hpp"

namespace stirdem {
namespace {

TEST(ResumeOnTwoThreads, AKilledRunResumedEndsAsOneNeverStopped) {
  test::expect_killed_and_resumed_as_whole(test::scratch_dir("resume-2"), test::resumable_case(),
                                           2);
}

TEST(ResumeOnTwoThreads, AKilledWetRunResumedEndsAsOneNeverStopped) {
  // Every slurry force on: the drag coefficients, the flow's speed of the forces and the
  // energy of the half kick in flight are in the checkpoint.
  test::expect_killed_and_resumed_as_whole(test::scratch_dir("resume-wet"),
                                           test::resumable_case() +
                                               "\n[slurry]\nsolids_mass_kg = 0.1\n"
                                               "solids_density_kg_m3 = 2670\nwater_mass_kg = 0.1\n"
                                               "flow = \"solid_body\"\nrotational_drag = true\n"
                                               "drag_refresh_steps = 7\n",
                                           2);
}

TEST(ResumeOnTwoThreads, AKilledRunWithTheSolvedSlurryResumedEndsAsOneNeverStopped) {
  // The fluid's velocity and voidage, the samples at the beads (both sets: the forces in flight
  // were set by the older), each bead's summed impulse, the implicit drag's last momentum and
  // the energies spread over the interval are in the checkpoint.
  test::expect_killed_and_resumed_as_whole(test::scratch_dir("resume-solved"),
                                           test::resumable_case() +
                                               "\n[slurry]\ndensity_kg_m3 = 1450\n"
                                               "viscosity_Pa_s = 0.0025\nvolume_m3 = 4e-5\n"
                                               "flow = \"solved\"\nfluid_cell_m = 0.004\n"
                                               "rotational_drag = true\ndrag_refresh_steps = 7\n",
                                           2);
}

}  // namespace
}  // namespace stirdem
