// SPDX-License-Identifier: MIT
// The recorders' window started later (SamplingRecorders::drop_before): on the small pin mill
// with fields and wear on, recorders that ran from the start, less what they held as a later
// power interval closed, hold what recorders started there hold.

#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include "stirdem/analyze/sampling_recorders.hpp"
#include "stirdem/app/mill_job.hpp"
#include "stirdem/case/mill_case.hpp"
#include "support/cli.hpp"

namespace stirdem {
namespace {

using Classes = std::map<std::tuple<int, int, int, int, int>, SpectrumAnalyzer::Bin>;

// Every class with events of every row: (measure, kind, species, size class, class).
Classes spectrum_classes(const SpectrumAnalyzer& a) {
  Classes out;
  a.for_each_row([&](const SpectrumAnalyzer::Key& key, const SpectrumAnalyzer::Row& row) {
    row.for_each([&](int k, const SpectrumAnalyzer::Bin& b) {
      out[{static_cast<int>(key.measure), static_cast<int>(key.kind), key.species, key.size_class,
           k}] = b;
    });
  });
  return out;
}

TEST(RecorderWindow, CutAtALaterIntervalHoldsWhatRecordersStartedThereHold) {
  const std::string text = test::read_text(test::example("08_small_pin_mill")) +
                           "\n[fields]\nrecord = true\n\n[wear]\nrecord = true\n";
  const MillCase c = parse_mill_case(text, "window");
  Simulation sim(c.setup, c.settings);
  fill_mill(sim, c);
  sim.initialize();
  for (int k = 0; k < 3000; ++k) sim.step();  // (falling, stirred: many contacts)

  SamplingRecorders whole(sim, c);
  auto step_to_interval = [&](int intervals, SamplingRecorders* also) {
    for (int closed = 0; closed < intervals;) {
      sim.step();
      if (also) also->on_step(sim);
      closed += whole.on_step(sim) ? 1 : 0;
    }
  };
  step_to_interval(3, nullptr);
  ByteWriter then;
  whole.save(then);
  SamplingRecorders later(sim, c, true);
  step_to_interval(6, &later);
  SamplingRecorders earlier(sim, c, true);
  ByteReader bytes(then.bytes(), "earlier");
  earlier.load(bytes);
  whole.drop_before(earlier);

  // The power intervals and the window's ledger: the same numbers.
  ASSERT_EQ(whole.power().samples().size(), 6u);
  ASSERT_EQ(later.power().samples().size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(whole.power().samples()[k].time_s, later.power().samples()[k].time_s);
    EXPECT_EQ(whole.power().samples()[k].power_W, later.power().samples()[k].power_W);
  }
  EXPECT_EQ(whole.power().window_start().group_work_J, later.power().window_start().group_work_J);

  // The spectra: the same events in the same classes, their energies to round-off.
  const Classes a = spectrum_classes(whole.spectra());
  const Classes b = spectrum_classes(later.spectra());
  ASSERT_GT(b.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j) {
    EXPECT_EQ(i->first, j->first);
    EXPECT_EQ(i->second.events, j->second.events);
    EXPECT_NEAR(i->second.energy_J, j->second.energy_J, 1e-9 * std::abs(j->second.energy_J));
  }
  for (ContactKind kind : {ContactKind::bead_bead, ContactKind::bead_wall})
    EXPECT_EQ(whole.spectra().events(kind), later.spectra().events(kind));

  // The fields' contact sums and the wear sums: to round-off of the sums they are cut from.
  const FieldRecorder& fw = *whole.fields();
  const FieldRecorder& fl = *later.fields();
  EXPECT_NEAR(fw.window_s(), fl.window_s(), 1e-12);
  double scale = 0.0;
  for (const FieldCell& cell : fl.frames()[0].cells) scale += cell.channel_J.losses();
  ASSERT_GT(scale, 0.0);
  for (std::size_t f = 0; f < fl.frames().size(); ++f)
    for (std::size_t k = 0; k < fl.frames()[f].cells.size(); ++k) {
      const FieldCell& x = fw.frames()[f].cells[k];
      const FieldCell& y = fl.frames()[f].cells[k];
      EXPECT_NEAR(x.channel_J.losses(), y.channel_J.losses(), 1e-9 * scale);
      EXPECT_NEAR(x.impacts, y.impacts, 1e-9);
    }
  // (The particles are sampled on each recorder's own clock: the same number of samples.)
  EXPECT_NEAR(static_cast<double>(fw.state_samples()), static_cast<double>(fl.state_samples()),
              1.0);
  const WearRecorder& ww = *whole.wear();
  const WearRecorder& wl = *later.wear();
  EXPECT_NEAR(ww.window_s(), wl.window_s(), 1e-12);
  for (std::size_t i = 0; i < wl.beads().size(); ++i) {
    EXPECT_NEAR(ww.beads()[i].normal_J(), wl.beads()[i].normal_J(), 1e-9 * scale);
    EXPECT_NEAR(ww.beads()[i].shear_J(), wl.beads()[i].shear_J(), 1e-9 * scale);
    EXPECT_NEAR(ww.beads()[i].archard_N_m, wl.beads()[i].archard_N_m,
                1e-9 * (1.0 + wl.beads()[i].archard_N_m));
    EXPECT_NEAR(ww.beads()[i].impacts, wl.beads()[i].impacts, 1e-9);
  }
  for (std::size_t m = 0; m < wl.maps().size(); ++m)
    for (std::size_t k = 0; k < wl.maps()[m].cells().size(); ++k)
      EXPECT_NEAR(ww.maps()[m].cells()[k].channel_J.losses(),
                  wl.maps()[m].cells()[k].channel_J.losses(), 1e-9 * scale);
}

}  // namespace
}  // namespace stirdem
