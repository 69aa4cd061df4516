// SPDX-License-Identifier: MIT
// A run on two threads killed with SIGKILL and resumed ends bitwise equal to a run that was
// never stopped, dry and wet (resume_test.cpp has the rest, on one thread). A test executable
// of its own, so that CTest gives it both cores.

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

}  // namespace
}  // namespace stirdem
