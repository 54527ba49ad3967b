// orbmaint/io/leo/table1.hpp: the spacecraft configurations of Gardner (1994) Table 1 and their labels.
//
// Table 1 varies three parameters over five values each; a configuration is named by three
// digits, the 1-based indices of its T/D, B and Isp in these lists: "234" is T/D 75, B 150
// kg/m^2, Isp 1000 s. B and Isp become B_bar and p_bar with the factors of catalogue.hpp.
#pragma once

#include <array>
#include <string>

#include "orbmaint/io/leo/catalogue.hpp"

namespace orbmaint::leo {

inline constexpr std::array<double, 5> kTable1Td = {50, 75, 100, 250, 500};
inline constexpr std::array<double, 5> kTable1BKgM2 = {50, 75, 150, 300, 500};
inline constexpr std::array<double, 5> kTable1IspS = {100, 250, 500, 1000, 3000};

struct Table1Configuration {
  double td, bbar, pbar;
};

// The configuration of a three-digit label, each digit 1-5; throws InvalidInput naming `flag`.
inline Table1Configuration table1_configuration(const std::string& label, const std::string& flag) {
  auto digit = [&](std::size_t i) {
    if (label.size() != 3 || label[i] < '1' || label[i] > '5')
      throw InvalidInput(flag, "must be three digits 1-5 (T/D, B, Isp indices of Table 1), not '" + label + "'");
    return static_cast<std::size_t>(label[i] - '1');
  };
  const std::size_t a = digit(0), b = digit(1), c = digit(2);
  return {kTable1Td[a], kBbarPerB * kTable1BKgM2[b], kPbarTimesIsp / kTable1IspS[c]};
}

}  // namespace orbmaint::leo
