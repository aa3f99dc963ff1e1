// The Gauss-Markov current: stationary mean and variance sigma^2 / (2 mu) and lag-one
// autocorrelation exp(-mu h) of the exact discretisation (ocean_current.h) over a long
// seeded run, with tolerances from the AR(1) sampling variances; seeds; profile;
// validation.
#include "dynamics_client/environment/ocean_current.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace bathyray {
namespace {

EnvironmentModel GaussMarkov(double mu, double sigma) {
  v1::EnvironmentSpec spec;
  spec.mutable_current()->set_speed_mps(0.5);
  spec.mutable_current()->set_direction_deg(90.0);
  spec.mutable_current()->set_speed_mu_per_s(mu);
  spec.mutable_current()->set_speed_sigma_mps_per_sqrt_s(sigma);
  spec.mutable_current()->set_speed_max_mps(5.0);
  return MakeEnvironmentModel(spec);
}

TEST(OceanCurrentTest, StationaryMeanVarianceAndCorrelationMatchTheory) {
  const double mu = 0.05, sigma = 0.02, h = 0.1;
  const EnvironmentModel env = GaussMarkov(mu, sigma);
  OceanCurrent current(env.current, 7);
  // Burn in 10 time constants, then sample.
  for (int i = 0; i < 2000; ++i) current.Step(h);
  const int n = 2'000'000;
  double sum = 0.0, sum2 = 0.0, sum_lag = 0.0, previous = current.speed_mps() - 0.5;
  for (int i = 0; i < n; ++i) {
    current.Step(h);
    const double x = current.speed_mps() - 0.5;
    sum += x;
    sum2 += x * x;
    sum_lag += x * previous;
    previous = x;
  }
  const double variance = sigma * sigma / (2.0 * mu);
  const double phi = std::exp(-mu * h);
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  const double rho1 = (sum_lag / n - mean * mean) / var;
  // AR(1): Var(mean) = var/n (1+phi)/(1-phi); Var(s^2) = 2 var^2/n (1+phi^2)/(1-phi^2).
  const double sd_mean = std::sqrt(variance / n * (1.0 + phi) / (1.0 - phi));
  const double sd_var = variance * std::sqrt(2.0 / n * (1.0 + phi * phi) / (1.0 - phi * phi));
  EXPECT_NEAR(mean, 0.0, 4.0 * sd_mean);
  EXPECT_NEAR(var, variance, 4.0 * sd_var);
  // Bartlett: Var(r1) = (1 - phi^2) / n for an AR(1) process.
  EXPECT_NEAR(rho1, phi, 4.0 * std::sqrt((1.0 - phi * phi) / n));
  EXPECT_NEAR(current.direction_rad(), std::numbers::pi / 2.0, 1e-15);  // no direction process
}

TEST(OceanCurrentTest, SameSeedSameCurrentOtherSeedOther) {
  const EnvironmentModel env = GaussMarkov(0.1, 0.05);
  OceanCurrent a(env.current, 42), b(env.current, 42), c(env.current, 43);
  for (int i = 0; i < 1000; ++i) {
    a.Step(0.01);
    b.Step(0.01);
    c.Step(0.01);
  }
  EXPECT_EQ(a.speed_mps(), b.speed_mps());
  EXPECT_NE(a.speed_mps(), c.speed_mps());
}

TEST(OceanCurrentTest, BoundsHoldAndProfileScalesWithDepth) {
  v1::EnvironmentSpec spec;
  auto* c = spec.mutable_current();
  c->set_speed_mps(0.2);
  c->set_direction_deg(0.0);
  c->set_speed_sigma_mps_per_sqrt_s(0.5);  // mu = 0: a bounded random walk
  c->set_speed_min_mps(0.1);
  c->set_speed_max_mps(0.3);
  auto* p0 = c->add_profile();
  p0->set_depth_m(0.0);
  p0->set_speed_factor(1.0);
  auto* p1 = c->add_profile();
  p1->set_depth_m(100.0);
  p1->set_speed_factor(0.0);
  const EnvironmentModel env = MakeEnvironmentModel(spec);
  OceanCurrent current(env.current, 1);
  for (int i = 0; i < 10000; ++i) {
    current.Step(0.1);
    ASSERT_GE(current.speed_mps(), 0.1 - 1e-12);
    ASSERT_LE(current.speed_mps(), 0.3 + 1e-12);
  }
  const double v = current.speed_mps();
  EXPECT_NEAR(current.VelocityAt_W_mps(25.0).x(), 0.75 * v, 1e-12);
  EXPECT_NEAR(current.VelocityAt_W_mps(25.0).y(), 0.0, 1e-12);
  EXPECT_NEAR(current.VelocityAt_W_mps(-5.0).x(), v, 1e-12);
  EXPECT_NEAR(current.VelocityAt_W_mps(500.0).x(), 0.0, 1e-12);
}

TEST(OceanCurrentTest, ValidationNamesFieldAndValue) {
  v1::EnvironmentSpec spec;
  spec.mutable_current()->set_speed_mu_per_s(-1.0);
  try {
    MakeEnvironmentModel(spec);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("current.speed_mu_per_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  v1::EnvironmentSpec density;
  density.set_water_density_kgpm3(500.0);
  EXPECT_THROW(MakeEnvironmentModel(density), std::invalid_argument);
  EXPECT_DOUBLE_EQ(MakeEnvironmentModel(v1::EnvironmentSpec()).water_density_kgpm3, 1026.0);
}

}  // namespace
}  // namespace bathyray
