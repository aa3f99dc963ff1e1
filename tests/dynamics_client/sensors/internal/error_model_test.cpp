#include "dynamics_client/sensors/internal/error_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace bathyray {
namespace {

struct Moments {
  double mean = 0.0;
  double variance = 0.0;  // unbiased
};

Moments MomentsOf(const std::vector<double>& x) {
  Moments m;
  const double n = static_cast<double>(x.size());
  m.mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double ss = 0.0;
  for (double v : x) ss += (v - m.mean) * (v - m.mean);
  m.variance = ss / (n - 1.0);
  return m;
}

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

std::string ThrowMessage(const v1::ErrorModelSpec& spec) {
  try {
    ErrorModel model(spec, 3, 1, "imu.accelerometer");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ErrorModelTest, WhiteNoiseHasItsMeanStddevAndIsGaussian) {
  v1::ErrorModelSpec spec;
  spec.set_white_noise_stddev(0.5);
  spec.set_bias(0.2);
  ErrorModel model(spec, 1, 42, "x");
  const int n = 20000;
  std::vector<double> y;
  for (int i = 0; i < n; ++i) y.push_back(*model.Apply(1.0, 0.01 * i));
  const Moments m = MomentsOf(y);
  // Mean estimator std sigma / sqrt(n); variance estimator std sigma^2 sqrt(2 / (n - 1)).
  EXPECT_NEAR(m.mean, 1.2, 5.0 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(m.variance, 0.25, 5.0 * 0.25 * std::sqrt(2.0 / (n - 1)));
  // Kolmogorov-Smirnov against N(1.2, 0.5^2): critical value at alpha = 0.001 is
  // 1.949 / sqrt(n).
  std::sort(y.begin(), y.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double f = NormalCdf((y[static_cast<size_t>(i)] - 1.2) / 0.5);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  EXPECT_LT(d, 1.949 / std::sqrt(n));
}

TEST(ErrorModelTest, ComponentsGetIndependentNoise) {
  v1::ErrorModelSpec spec;
  spec.set_white_noise_stddev(1.0);
  ErrorModel model(spec, 3, 7, "x");
  const int n = 20000;
  double sxy = 0.0;
  for (int i = 0; i < n; ++i) {
    double v[3] = {0.0, 0.0, 0.0};
    ASSERT_TRUE(model.Apply(0.1 * i, v));
    sxy += v[0] * v[1];
  }
  // Sample correlation of independent unit normals has std 1 / sqrt(n).
  EXPECT_NEAR(sxy / n, 0.0, 5.0 / std::sqrt(n));
}

TEST(ErrorModelTest, ConstantBiasWithoutNoiseIsExact) {
  v1::ErrorModelSpec spec;
  spec.set_bias(-0.75);
  ErrorModel model(spec, 1, 1, "x");
  for (int i = 0; i < 10; ++i) EXPECT_EQ(*model.Apply(2.0 * i, i), 2.0 * i - 0.75);
}

TEST(ErrorModelTest, BiasRandomWalkVarianceGrowsAsSigmaSquaredTime) {
  const double sigma = 0.3;  // per sqrt(s)
  v1::ErrorModelSpec spec;
  spec.set_bias_random_walk_stddev_per_sqrt_s(sigma);
  const int runs = 4000;
  for (const double dt_s : {1.0, 0.1}) {
    std::vector<double> at_2s, at_10s;
    for (int run = 0; run < runs; ++run) {
      ErrorModel model(spec, 1, static_cast<uint64_t>(run) + 1000, "x");
      const int steps = static_cast<int>(std::lround(10.0 / dt_s));
      for (int k = 0; k <= steps; ++k) {
        const double t_s = k * dt_s;
        const double y = *model.Apply(0.0, t_s);
        if (k == static_cast<int>(std::lround(2.0 / dt_s))) at_2s.push_back(y);
        if (k == steps) at_10s.push_back(y);
      }
    }
    for (const auto& [samples, t_s] : {std::pair{&at_2s, 2.0}, std::pair{&at_10s, 10.0}}) {
      const Moments m = MomentsOf(*samples);
      const double var = sigma * sigma * t_s;
      EXPECT_NEAR(m.mean, 0.0, 5.0 * std::sqrt(var / runs)) << "t " << t_s << " dt " << dt_s;
      EXPECT_NEAR(m.variance, var, 5.0 * var * std::sqrt(2.0 / (runs - 1)))
          << "t " << t_s << " dt " << dt_s;
    }
  }
}

TEST(ErrorModelTest, DropoutsAtTheRequestedRate) {
  for (const double p : {0.0, 0.05, 0.3, 1.0}) {
    v1::ErrorModelSpec spec;
    spec.set_dropout_probability(p);
    ErrorModel model(spec, 1, 99, "x");
    const int n = 20000;
    int dropped = 0;
    for (int i = 0; i < n; ++i) dropped += model.Apply(1.0, i).has_value() ? 0 : 1;
    // Binomial(n, p): 5 standard deviations (exact at p = 0 and 1).
    EXPECT_NEAR(dropped, n * p, 5.0 * std::sqrt(n * p * (1.0 - p))) << "p " << p;
  }
}

TEST(ErrorModelTest, DropoutsDoNotChangeTheNoiseOfSurvivingSamples) {
  v1::ErrorModelSpec clean;
  clean.set_white_noise_stddev(1.0);
  clean.set_bias_random_walk_stddev_per_sqrt_s(0.1);
  v1::ErrorModelSpec lossy = clean;
  lossy.set_dropout_probability(0.4);
  ErrorModel a(clean, 1, 5, "x");
  ErrorModel b(lossy, 1, 5, "x");
  int survived = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::optional<double> ya = a.Apply(0.0, i);
    const std::optional<double> yb = b.Apply(0.0, i);
    if (yb) {
      EXPECT_EQ(*yb, *ya);
      ++survived;
    }
  }
  EXPECT_GT(survived, 500);
  EXPECT_LT(survived, 700);
}

TEST(ErrorModelTest, StuckAtHoldsTheLastReadingThenResumes) {
  v1::ErrorModelSpec spec;
  spec.set_white_noise_stddev(1.0);
  spec.mutable_stuck_at()->set_start_s(5.0);
  spec.mutable_stuck_at()->set_duration_s(3.0);
  ErrorModel model(spec, 2, 3, "x");
  double held[2] = {0.0, 0.0};
  for (int i = 0; i <= 12; ++i) {
    double v[2] = {10.0 * i, -1.0 * i};
    ASSERT_TRUE(model.Apply(i, v));
    if (i == 4) {
      held[0] = v[0];
      held[1] = v[1];
    }
    if (i >= 5 && i < 8) {
      EXPECT_EQ(v[0], held[0]) << i;
      EXPECT_EQ(v[1], held[1]) << i;
      EXPECT_TRUE(model.stuck());
    }
    if (i >= 8) {
      EXPECT_NEAR(v[0], 10.0 * i, 6.0) << i;  // live again (noise 1)
      EXPECT_FALSE(model.stuck());
    }
  }
}

TEST(ErrorModelTest, StuckAtGivenValueHoldsItForever) {
  v1::ErrorModelSpec spec;
  spec.set_white_noise_stddev(0.1);
  spec.mutable_stuck_at()->set_start_s(2.0);
  spec.mutable_stuck_at()->set_value(-3.5);
  ErrorModel model(spec, 1, 3, "x");
  for (int i = 0; i < 100; ++i) {
    const double y = *model.Apply(i, i);
    if (i >= 2) {
      EXPECT_EQ(y, -3.5);
    } else {
      EXPECT_NEAR(y, i, 1.0);
    }
  }
}

TEST(ErrorModelTest, StuckOnsetWithProbabilityPerSampleIsGeometric) {
  const double p = 0.1;
  v1::ErrorModelSpec spec;
  spec.mutable_stuck_at()->set_start_s(0.0);
  spec.mutable_stuck_at()->set_probability_per_sample(p);
  spec.mutable_stuck_at()->set_value(0.0);
  const int runs = 2000;
  double sum = 0.0;
  for (int run = 0; run < runs; ++run) {
    ErrorModel model(spec, 1, static_cast<uint64_t>(run), "x");
    int k = 1;
    while (*model.Apply(1.0, k) != 0.0) ++k;
    sum += k;
  }
  // Trials to the first success: mean 1/p, std sqrt(1-p)/p.
  EXPECT_NEAR(sum / runs, 1.0 / p, 5.0 * std::sqrt(1.0 - p) / p / std::sqrt(runs));
}

TEST(ErrorModelTest, VoltageGainMultipliesTheReading) {
  v1::ErrorModelSpec spec;
  spec.set_voltage_gain(1.1);
  spec.set_bias(0.5);
  ErrorModel constant(spec, 1, 1, "x");
  EXPECT_DOUBLE_EQ(*constant.Apply(2.0, 0.0), 1.1 * 2.5);
  spec.set_voltage_gain_drift_per_s(-0.01);
  ErrorModel drifting(spec, 1, 1, "x");
  EXPECT_DOUBLE_EQ(*drifting.Apply(2.0, 10.0), (1.1 - 0.1) * 2.5);
  v1::ErrorModelSpec unset;
  ErrorModel unity(unset, 1, 1, "x");
  EXPECT_EQ(*unity.Apply(2.0, 0.0), 2.0);
}

TEST(ErrorModelTest, QuantisesToTheResolution) {
  v1::ErrorModelSpec spec;
  spec.set_resolution(0.25);
  ErrorModel model(spec, 1, 1, "x");
  EXPECT_EQ(*model.Apply(0.3, 0.0), 0.25);
  EXPECT_EQ(*model.Apply(0.4, 1.0), 0.5);
  EXPECT_EQ(*model.Apply(-1.1, 2.0), -1.0);
  // With noise the output stays on the grid and within half a step of the noisy value;
  // its mean is unbiased (uniform quantisation error, variance q^2 / 12).
  spec.set_white_noise_stddev(1.0);
  ErrorModel noisy(spec, 1, 2, "x");
  const int n = 20000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double y = *noisy.Apply(0.1, i);
    EXPECT_EQ(std::remainder(y, 0.25), 0.0);
    sum += y;
  }
  EXPECT_NEAR(sum / n, 0.1, 5.0 * std::sqrt(1.0 + 0.25 * 0.25 / 12.0) / std::sqrt(n));
}

TEST(ErrorModelTest, RangeLimitsClampOrInvalidate) {
  v1::ErrorModelSpec spec;
  spec.set_min_value(-1.0);
  spec.set_max_value(2.0);
  ErrorModel clamp(spec, 2, 1, "x");
  double v[2] = {5.0, -7.0};
  ASSERT_TRUE(clamp.Apply(0.0, v));
  EXPECT_EQ(v[0], 2.0);
  EXPECT_EQ(v[1], -1.0);
  spec.set_out_of_range(v1::OUT_OF_RANGE_INVALID);
  ErrorModel invalid(spec, 2, 1, "x");
  double w[2] = {1.0, 2.5};
  EXPECT_FALSE(invalid.Apply(0.0, w));
  double u[2] = {1.0, 2.0};
  EXPECT_TRUE(invalid.Apply(1.0, u));
  EXPECT_EQ(u[1], 2.0);
}

TEST(ErrorModelTest, SameSeedSameReadingsDifferentSeedDifferent) {
  v1::ErrorModelSpec spec;
  spec.set_white_noise_stddev(0.2);
  spec.set_bias_random_walk_stddev_per_sqrt_s(0.05);
  spec.set_dropout_probability(0.1);
  ErrorModel a(spec, 3, 11, "x"), b(spec, 3, 11, "x"), c(spec, 3, 12, "x");
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    double va[3] = {1, 2, 3}, vb[3] = {1, 2, 3}, vc[3] = {1, 2, 3};
    const bool oa = a.Apply(0.1 * i, va), ob = b.Apply(0.1 * i, vb), oc = c.Apply(0.1 * i, vc);
    ASSERT_EQ(oa, ob);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(va[k], vb[k]);
    if (oa != oc || va[0] != vc[0]) ++differ;
  }
  EXPECT_GT(differ, 190);
}

TEST(ErrorModelTest, ForcedFaultsDropAndHold) {
  v1::ErrorModelSpec spec;
  spec.set_white_noise_stddev(0.5);
  ErrorModel model(spec, 1, 4, "x");
  const double before = *model.Apply(1.0, 0.0);
  model.ForceStuck(true);
  for (int i = 1; i < 5; ++i) EXPECT_EQ(*model.Apply(100.0 * i, i), before);
  model.ForceStuck(false);
  EXPECT_NEAR(*model.Apply(50.0, 5.0), 50.0, 3.0);
  model.ForceDropout(true);
  EXPECT_FALSE(model.Apply(1.0, 6.0).has_value());
  model.ForceDropout(false);
  EXPECT_TRUE(model.Apply(1.0, 7.0).has_value());
}

TEST(ErrorModelTest, TimeMustNotGoBackwards) {
  ErrorModel model(v1::ErrorModelSpec(), 1, 1, "x");
  ASSERT_TRUE(model.Apply(0.0, 2.0).has_value());
  EXPECT_TRUE(model.Apply(0.0, 2.0).has_value());
  EXPECT_THROW(model.Apply(0.0, 1.0), std::invalid_argument);
  double three[3] = {0, 0, 0};
  EXPECT_THROW(model.Apply(3.0, three), std::invalid_argument);
}

TEST(ErrorModelTest, InvalidSpecsNameTheFieldAndValue) {
  v1::ErrorModelSpec spec;
  spec.set_white_noise_stddev(-1.0);
  EXPECT_EQ(ThrowMessage(spec),
            "imu.accelerometer.white_noise_stddev = -1: must be finite and >= 0");
  spec = v1::ErrorModelSpec();
  spec.set_dropout_probability(1.5);
  EXPECT_EQ(ThrowMessage(spec), "imu.accelerometer.dropout_probability = 1.5: must be in [0, 1]");
  spec = v1::ErrorModelSpec();
  spec.set_min_value(2.0);
  spec.set_max_value(1.0);
  EXPECT_EQ(ThrowMessage(spec), "imu.accelerometer.max_value = 1: must be > min_value = 2");
  spec = v1::ErrorModelSpec();
  spec.mutable_stuck_at()->set_probability_per_sample(-0.1);
  EXPECT_EQ(ThrowMessage(spec),
            "imu.accelerometer.stuck_at.probability_per_sample = -0.1: must be in [0, 1]");
  spec = v1::ErrorModelSpec();
  spec.set_resolution(std::nan(""));
  EXPECT_NE(ThrowMessage(spec).find("imu.accelerometer.resolution = nan"), std::string::npos);
  EXPECT_THROW(ErrorModel(v1::ErrorModelSpec(), 5, 1, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace bathyray
