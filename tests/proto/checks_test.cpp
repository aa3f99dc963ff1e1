#include "proto/checks.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace bathyray {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The message of the exception E that f throws, or "" (and a test failure) when it does
// not throw E.
template <typename E, typename F>
std::string MessageOf(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (...) {
    ADD_FAILURE() << "threw another exception type";
    return "";
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

TEST(ThrowTest, StreamsThePartsWithTenDigitsAndKeepsTheExceptionType) {
  EXPECT_EQ(MessageOf<std::invalid_argument>(
                [] { ThrowInvalidArgument("a.b_m must be > ", 1, ", got ", 1.0 / 3.0); }),
            "a.b_m must be > 1, got 0.3333333333");
  const std::string runtime =
      MessageOf<std::runtime_error>([] { Throw<std::runtime_error>("f.yaml", ": ", "bad"); });
  EXPECT_EQ(runtime, "f.yaml: bad");
}

TEST(CheckMessageTest, TheTwoWordings) {
  EXPECT_EQ(CheckMessage("dvl.beam_angle_rad", "must be in (0, pi/2)", 2.0),
            "dvl.beam_angle_rad must be in (0, pi/2), got 2");
  EXPECT_EQ(CheckMessage("dvl.beam_angle_rad", "must be in (0, pi/2)", 2.0, CheckWording::kValueIs),
            "dvl.beam_angle_rad = 2: must be in (0, pi/2)");
  // kGotValue rounds to 10 digits, kValueIs writes what reads back as the same double.
  EXPECT_EQ(CheckMessage("x", "must be > 1", 0.1 + 0.2), "x must be > 1, got 0.3");
  EXPECT_EQ(CheckMessage("x", "must be > 1", 0.1 + 0.2, CheckWording::kValueIs),
            "x = 0.30000000000000004: must be > 1");
  EXPECT_EQ(CheckMessage("n", "must be >= 1", 0), "n must be >= 1, got 0");
}

TEST(RequireTest, FiniteRefusesNaNAndInfinities) {
  EXPECT_EQ(RequireFinite(-2.5, "f"), -2.5);
  EXPECT_EQ(MessageOf<std::invalid_argument>([] { RequireFinite(kNaN, "f"); }),
            "f must be finite, got nan");
  EXPECT_EQ(
      MessageOf<std::invalid_argument>([] { RequireFinite(-kInf, "f", CheckWording::kValueIs); }),
      "f = -inf: must be finite");
}

TEST(RequireTest, PositiveRefusesZeroNegativeAndNonFinite) {
  EXPECT_EQ(RequirePositive(1e-300, "p"), 1e-300);
  EXPECT_EQ(MessageOf<std::invalid_argument>([] { RequirePositive(0.0, "p"); }),
            "p must be finite and > 0, got 0");
  EXPECT_EQ(MessageOf<std::invalid_argument>([] { RequirePositive(kInf, "p"); }),
            "p must be finite and > 0, got inf");
  EXPECT_THROW(RequirePositive(-1.0, "p"), std::invalid_argument);
  EXPECT_THROW(RequirePositive(kNaN, "p"), std::invalid_argument);
}

TEST(RequireTest, NonNegativeTakesZeroAndRefusesNegativeAndNonFinite) {
  EXPECT_EQ(RequireNonNegative(0.0, "n"), 0.0);
  EXPECT_EQ(MessageOf<std::invalid_argument>(
                [] { RequireNonNegative(-1.0, "imu.white_noise_stddev", CheckWording::kValueIs); }),
            "imu.white_noise_stddev = -1: must be finite and >= 0");
  EXPECT_EQ(MessageOf<std::invalid_argument>([] { RequireNonNegative(kNaN, "n"); }),
            "n must be finite and >= 0, got nan");
  EXPECT_THROW(RequireNonNegative(kInf, "n"), std::invalid_argument);
}

TEST(RequireTest, InRangeIsClosedAndRefusesNaN) {
  EXPECT_EQ(RequireInRange(0.0, 0.0, 1.0, "q"), 0.0);
  EXPECT_EQ(RequireInRange(1.0, 0.0, 1.0, "q"), 1.0);
  EXPECT_EQ(MessageOf<std::invalid_argument>(
                [] { RequireInRange(1.5, 0.0, 1.0, "q", CheckWording::kValueIs); }),
            "q = 1.5: must be in [0, 1]");
  EXPECT_EQ(MessageOf<std::invalid_argument>([] { RequireInRange(-0.5, 1.0 / 3.0, 2.0, "q"); }),
            "q must be in [0.3333333333, 2], got -0.5");
  EXPECT_EQ(MessageOf<std::invalid_argument>([] { RequireInRange(kNaN, 0.0, 1.0, "q"); }),
            "q must be in [0, 1], got nan");
}

TEST(RequireTest, RequireUsesTheCallersRule) {
  EXPECT_NO_THROW(Require(true, 5.0, "r", "must be odd"));
  EXPECT_EQ(MessageOf<std::invalid_argument>([] { Require(false, 4.0, "r", "must be odd"); }),
            "r must be odd, got 4");
}

}  // namespace
}  // namespace bathyray
