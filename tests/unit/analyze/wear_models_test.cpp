// SPDX-License-Identifier: MIT
// The wear models and their population balance: closed forms of the shrinking beads, the
// fitted diameter exponent, and a calibration that gives back the loss it was calibrated on.

#include <gtest/gtest.h>

#include <cmath>

#include "stirdem/analyze/wear_models.hpp"
#include "stirdem/core/constants.hpp"

namespace stirdem {
namespace {

BeadDriver bead(double d, double shear_W, double normal_W = 0.0) {
  BeadDriver b;
  b.size_class = "beads";
  b.diameter_m = d;
  b.mass_kg = 4000.0 * pi / 6.0 * d * d * d;
  b.rates.shear_W = shear_W;
  b.rates.normal_W = normal_W;
  b.rates.archard_W = 2.0 * shear_W;
  b.rates.impact_shear_above_W = 0.5 * shear_W;
  return b;
}

TEST(WearModels, DriversOfEachModel) {
  const BeadDriver b = bead(0.005, 0.01, 0.004);
  EXPECT_DOUBLE_EQ(wear_driver({WearModel::energy, 1.0, 0.0}, b), 0.01);
  EXPECT_DOUBLE_EQ(wear_driver({WearModel::energy, 1.0, 0.5}, b), 0.012);
  EXPECT_NEAR(wear_driver({WearModel::archard, 1.0, 0.0}, b), 4000.0 * 0.02, 1e-9);
  EXPECT_DOUBLE_EQ(wear_driver({WearModel::shear_impact, 1.0, 0.0}, b), 0.005);
  EXPECT_EQ(constant_unit(WearModel::archard), "1/Pa");
  EXPECT_THROW(wear_model_of("finnie"), std::invalid_argument);
}

TEST(WearModels, ShrinkingBeadsFollowTheClosedForms) {
  const WearModelSpec spec{WearModel::energy, 1e-9, 0.0};
  const std::vector<BeadDriver> beads{bead(0.006, 0.02)};
  const double m0 = beads[0].mass_kg, rate = 1e-9 * 0.02, t = 100.0 * 3600.0;
  // a = 0: the mass rate stays, the loss is the rate times the time.
  EXPECT_NEAR(predict_wear(spec, beads, 0.0, 100.0).loss_kg, rate * t, 1e-15);
  // a = 2 (Bond's linear wear): the diameter falls at a constant rate, 2 m0' / (rho pi d0^2).
  const WearPrediction p2 = predict_wear(spec, beads, 2.0, 100.0);
  EXPECT_NEAR(p2.diameter_m[0], 0.006 - 2.0 * rate / (4000.0 * pi * 0.006 * 0.006) * t, 1e-15);
  // a = 3 (Prentice's volumetric wear): the mass decays exponentially at m0' / m0.
  const WearPrediction p3 = predict_wear(spec, beads, 3.0, 100.0);
  EXPECT_NEAR(p3.mass_kg[0] / m0, std::exp(-rate / m0 * t), 1e-12);
  // Long enough, a bead of a < 3 is gone.
  EXPECT_EQ(predict_wear(spec, beads, 2.0, 1e9).diameter_m[0], 0.0);
}

TEST(WearModels, DiameterExponentFitsAPowerLaw) {
  std::vector<BeadDriver> beads;
  for (double d : {0.004, 0.005, 0.006}) beads.push_back(bead(d, 0.3 * std::pow(d, 2.5)));
  EXPECT_NEAR(diameter_exponent({WearModel::energy, 1.0, 0.0}, beads), 2.5, 1e-12);
  // One size: nothing to fit.
  EXPECT_EQ(diameter_exponent({WearModel::energy, 1.0, 0.0}, {bead(0.005, 1.0), bead(0.005, 2.0)}),
            0.0);
}

TEST(WearModels, CalibrationGivesBackItsLoss) {
  std::vector<BeadDriver> beads;
  for (double d : {0.004, 0.005, 0.006})
    for (int k = 0; k < 50; ++k) beads.push_back(bead(d, 1e-3 * (1 + k % 7) * d / 0.005));
  for (WearModel model : {WearModel::energy, WearModel::archard, WearModel::shear_impact}) {
    WearModelSpec spec{model, 0.0, 0.2};
    const double a = diameter_exponent(spec, beads);
    spec.constant = calibrate_wear(spec, beads, a, {{2.0, 0.0168}});
    EXPECT_NEAR(predict_wear(spec, beads, a, 2.0).loss_kg, 0.0168, 1e-14) << name_of(model);
  }
  // Several runs: least squares, between the runs' own constants.
  WearModelSpec spec{WearModel::energy, 0.0, 0.0};
  const double k2 = calibrate_wear(spec, beads, 0.0, {{2.0, 0.0010}});
  const double k4 = calibrate_wear(spec, beads, 0.0, {{4.0, 0.0030}});
  const double both = calibrate_wear(spec, beads, 0.0, {{2.0, 0.0010}, {4.0, 0.0030}});
  EXPECT_GT(both, k2);
  EXPECT_LT(both, k4);
  // With the rates fixed the least-squares constant has a closed form.
  double driver = 0.0;
  for (const BeadDriver& b : beads) driver += b.rates.shear_W;
  const double x2 = driver * 2 * 3600, x4 = driver * 4 * 3600;
  EXPECT_NEAR(both / ((0.0010 * x2 + 0.0030 * x4) / (x2 * x2 + x4 * x4)), 1.0, 1e-9);
}

}  // namespace
}  // namespace stirdem
