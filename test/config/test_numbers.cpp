// skyplan/config/Numbers.h: the project's one number formatter family and median. The formatters
// replaced private copies (an ostream, or snprintf with trailing zeros dropped); the differential
// tests below keep those copies as the reference and compare on random and edge-case values, so
// that no message, log or summary changes text.
#include "skyplan/config/Numbers.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using skyplan::formatFixed;
using skyplan::formatNumber;
using skyplan::formatTrimmed;
using skyplan::median;

// The replaced formatters, as they were.
std::string streamDefault(double v) {  // CityJson/GeoJson numberText, MapSource(Config) num,
  std::ostringstream s;                // PlannerRegistry formatNumber
  s << v;
  return s.str();
}
std::string streamPrecision(double v, int p) {  // BenchmarkRunner num(v, p), CityModelChecks num
  std::ostringstream s;                         // (10), PaperTable seconds (4), ratio (4)
  s << std::setprecision(p) << v;
  return s.str();
}
std::string streamFixed(double v, int d) {  // CityModelLoader fmt, PaperTable fixed, the summary's
  std::ostringstream s;                     // cells, the ratio from 1000 up
  s << std::fixed << std::setprecision(d) << v;
  return s.str();
}

// GridSearch's fmtPoint coordinate and `skyplan plan`'s coord(v, decimals), as they were.
std::string gridSearchCoordinate(double v) {
  if (!std::isfinite(v)) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  char b[400];
  std::snprintf(b, sizeof b, "%.6f", v);
  std::string c = b;
  c.erase(c.find_last_not_of('0') + 1);
  if (c.back() == '.') c.pop_back();
  if (c == "-0") c = "0";
  return c;
}
std::string planCoordinate(double v, int decimals) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char b[400];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  std::string s = b;
  if (s.find('.') != std::string::npos) {
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::vector<double> samples() {
  std::vector<double> v = {0.0,  -0.0, 1.0,     -1.0,   0.5,      1e-7, 123456789.0, 2.5,
                           0.125, 1e300, -1e-300, 0.2506, 4.4763e6, 1000.0, 999.95,
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::denorm_min()};
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> mant(-10.0, 10.0);
  std::uniform_int_distribution<int> exp10(-12, 12);
  for (int i = 0; i < 5000; ++i) v.push_back(mant(rng) * std::pow(10.0, exp10(rng)));
  return v;
}

TEST(Numbers, FormatNumberPrintsAsTheStreamDid) {
  for (double v : samples()) {
    EXPECT_EQ(formatNumber(v), streamDefault(v)) << v;
    for (int p : {3, 4, 6, 10, 12, 17}) EXPECT_EQ(formatNumber(v, p), streamPrecision(v, p)) << v;
  }
  EXPECT_EQ(formatNumber(0.5), "0.5");
  EXPECT_EQ(formatNumber(1e-7), "1e-07");
  EXPECT_EQ(formatNumber(123456789.0), "1.23457e+08");
  EXPECT_EQ(formatNumber(123456789.0, 10), "123456789");
}

TEST(Numbers, FormatFixedPrintsAsTheStreamDid) {
  for (double v : samples())
    for (int d : {0, 1, 2, 3, 4}) EXPECT_EQ(formatFixed(v, d), streamFixed(v, d)) << v;
  EXPECT_EQ(formatFixed(2.5, 2), "2.50");
  EXPECT_EQ(formatFixed(12345.6, 0), "12346");
}

TEST(Numbers, FormatTrimmedPrintsAsGridSearchAndSkyplanPlanDid) {
  std::vector<double> v = samples();
  v.push_back(-1e-9);
  v.push_back(78250.0);
  v.push_back(-0.125);
  v.push_back(4476312.5000001);
  for (double x : v) {
    EXPECT_EQ(formatTrimmed(x, 6), gridSearchCoordinate(x)) << x;
    if (std::isnan(x)) continue;  // `skyplan plan` prints every NaN as "nan" (its own rule)
    for (int d : {0, 1, 3, 6}) EXPECT_EQ(formatTrimmed(x, d), planCoordinate(x, d)) << x;
  }
  EXPECT_EQ(formatTrimmed(78250.0, 3), "78250");
  EXPECT_EQ(formatTrimmed(-0.125, 6), "-0.125");
  EXPECT_EQ(formatTrimmed(-1e-9, 6), "0");
  EXPECT_EQ(formatTrimmed(5.5, 0), "6");
}

TEST(Numbers, Median) {
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0, 10.0}), 2.5);
  EXPECT_DOUBLE_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(median({7.0}), 7.0);
  EXPECT_TRUE(std::isnan(median({})));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(median({nan, 4.0, nan, 2.0}), 3.0);  // NaNs left out
  EXPECT_TRUE(std::isnan(median({nan})));
  // Against sorting by hand, on random samples of odd and even sizes.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (std::size_t n = 1; n < 40; ++n) {
    std::vector<double> v(n);
    for (double& x : v) x = u(rng);
    std::vector<double> s = v;
    std::sort(s.begin(), s.end());
    const double expected = n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
    EXPECT_DOUBLE_EQ(median(v), expected) << n;
  }
}

}  // namespace
