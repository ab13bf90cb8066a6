#pragma once
/// \file Numbers.h
/// The project's number formatting for messages, logs and summaries, and its median, so that
/// every part of the library (and the tools) prints a number and summarises a sample the same
/// way. Header-only: no dependency beyond the standard library.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace skyplan {

/// `v` as an ostream prints it by default (general notation) with `precision` significant
/// digits: formatNumber(0.5) == "0.5", formatNumber(1e-7) == "1e-07", formatNumber(123456789)
/// == "1.23457e+08", formatNumber(123456789, 10) == "123456789".
inline std::string formatNumber(double v, int precision = 6) {
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

/// `v` in fixed notation with exactly `decimals` decimals: formatFixed(2.5, 2) == "2.50".
inline std::string formatFixed(double v, int decimals) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(decimals) << v;
  return os.str();
}

/// `v` in fixed notation with at most `decimals` decimals, trailing zeros (and a trailing '.')
/// dropped and "-0" as "0": formatTrimmed(78250.0, 3) == "78250", formatTrimmed(-0.125, 6) ==
/// "-0.125". Never in exponent notation, so city coordinates (1e5-1e7 m) print in full.
/// Non-finite values as formatNumber prints them ("inf", "-inf", "nan", "-nan").
inline std::string formatTrimmed(double v, int decimals) {
  if (!std::isfinite(v)) return formatNumber(v);
  std::string s = formatFixed(v, decimals);
  if (s.find('.') != std::string::npos) {
    s.erase(s.find_last_not_of('0') + 1);
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

/// Median of the values, NaNs left out (NaN for none); of an even count, the mean of the two
/// middle values.
inline double median(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return std::isnan(x); }),
               values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace skyplan
