// tests/test_config.cpp: configuration layers, the 1994 input file and the dimensional front end.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>

#include "config.hpp"

using namespace orbmaint;
using io::json;

namespace {
const std::string kSource = ORBMAINT_SOURCE_DIR;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const leo::InvalidInput& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("the Appendix D input file reads as printed", "[config]") {
  const json layer = io::read_legacy_input(kSource + "/configs/appendix-d.input");
  CHECK(layer.at("r0") == 1.0);
  CHECK(layer.at("m0") == 1.0);
  CHECK(layer.at("orbits") == 100.0);
  CHECK(layer.at("steps_per_orbit").get<double>() == 5000.0);
  CHECK(layer.at("print_interval") == 0.1);
  CHECK(layer.at("beta_bar") == 140.728674);
  CHECK(layer.at("td") == 75.0);
  CHECK(layer.at("bbar") == 2.403901513e4);
  CHECK(layer.at("pbar") == 0.7902309754);
}

TEST_CASE("the JSON sample and the legacy file with the typed-in values resolve alike", "[config]") {
  json from_legacy = io::normalise_layer(io::read_legacy_input(kSource + "/configs/appendix-d.input"), "legacy");
  from_legacy = io::merge_layers(from_legacy, {{"alpha_deg", 70.0}, {"dr", 0.001035681}, {"eth", -0.499492695},
                                               {"law", "legacy"}});
  const io::RunSpec a = io::resolve(from_legacy);
  const io::RunSpec b = io::resolve(io::normalise_layer(io::read_json_file(kSource + "/configs/appendix-d.json"), "c"));
  for (const char* k : {"td", "bbar", "pbar", "beta_bar", "alpha_deg", "r0", "m0", "dr", "eth", "orbits",
                        "steps_per_orbit", "print_interval", "law"})
    CHECK(a.resolved.at(k) == b.resolved.at(k));
  // A spacecraft's inputs keep the block (not its conversion): they are a valid run file again.
  const io::RunSpec c = io::resolve(io::normalise_layer(io::read_json_file(kSource + "/configs/platform-20t.json"), "c"));
  CHECK(c.inputs.contains("spacecraft"));
  CHECK(!c.inputs.contains("td"));
  CHECK(io::resolve(io::normalise_layer(c.inputs, "again")).resolved == c.resolved);
}

TEST_CASE("a dimensional spacecraft converts with Appendix B", "[config]") {
  // Table 1: B = 150 kg/m^2 is B_bar 2.404e4 with rho_b = 9.400e-10 kg/m^3 and r_b = 6638.137 km
  // (docs/model.md section 4: B_bar = 2.403901513e4 * B/150). Here m/(Cd A) = 150 exactly (m = 19800, A = 60, Cd = 2.2).
  const json nd = io::spacecraft_to_nondimensional({{"mass_kg", 19800.0}, {"area_m2", 60.0}, {"cd", 2.2},
                                                    {"thrust_to_drag", 75.0}, {"isp_s", 1000.0},
                                                    {"rb_km", 6638.137}, {"rho_b_kg_m3", 9.4e-10},
                                                    {"scale_height_km", 6638.137 / 140.728674}},
                                                   "spacecraft");
  // rho_b is printed to four digits (9.400e-10), so agreement is to ~5e-5: it is 1.2e-6 here.
  CHECK(std::fabs(nd.at("bbar").get<double>() / 2.403901513e4 - 1.0) < 5e-5);
  CHECK(std::fabs(nd.at("beta_bar").get<double>() - 140.728674) < 1e-9);
  CHECK(nd.at("td") == 75.0);
  // p_bar = V_b/(g0 Isp): by hand, V_b = sqrt(398600.4418/6638.137) km/s = 7749.00216 m/s and
  // g0 = 9.80665 m/s^2 give 0.79017831; the thesis's 0.7902309754 implies g0 = 9.806 m/s^2
  // (0.007 % apart), which g0_m_s2 reproduces.
  CHECK(std::fabs(nd.at("pbar").get<double>() - 0.79017831) < 1e-8);
  json with_g0 = {{"mass_kg", 19800.0}, {"area_m2", 60.0}, {"cd", 2.2}, {"thrust_to_drag", 75.0}, {"isp_s", 1000.0},
                  {"rb_km", 6638.137}, {"rho_b_kg_m3", 9.4e-10}, {"scale_height_km", 47.17}, {"g0_m_s2", 9.806}};
  CHECK(std::fabs(io::spacecraft_to_nondimensional(with_g0, "s").at("pbar").get<double>() - 0.7902309754) < 1e-6);
  // Thrust in newtons: T = TD * D0 with D0 = rho_b V_b^2 Cd A / 2.
  const double vb = std::sqrt(398600.4418 / 6638.137) * 1e3;
  const double d0 = 0.5 * 9.4e-10 * vb * vb * 2.2 * 60.0;
  const json nd2 = io::spacecraft_to_nondimensional({{"mass_kg", 19800.0}, {"area_m2", 60.0}, {"cd", 2.2},
                                                     {"thrust_n", 75.0 * d0}, {"isp_s", 1000.0},
                                                     {"altitude_km", 260.0}, {"rho_b_kg_m3", 9.4e-10},
                                                     {"scale_height_km", 47.17}},
                                                    "spacecraft");
  CHECK(std::fabs(nd2.at("td").get<double>() - 75.0) < 1e-9);
  CHECK(std::fabs(nd2.at("rb_km").get<double>() - 6638.137) < 1e-9);
}

TEST_CASE("flags override a band given lower down, and the band overrides dr and eth", "[config]") {
  json base = io::normalise_layer({{"band_km", 13.75}}, "config");
  json merged = io::merge_layers(base, io::normalise_layer({{"eth", -0.4995}}, "flag"));
  const io::RunSpec s = io::resolve(merged);
  CHECK(s.problem.dr == (13.75 / 2.0) / 6638.137);  // kept from the band
  CHECK(s.problem.eth == -0.4995);                       // overridden
  const io::RunSpec t = io::resolve(io::merge_layers(io::normalise_layer({{"dr", 0.002}}, "c"),
                                                     io::normalise_layer({{"band_km", 10.0}}, "f")));
  CHECK(std::fabs(t.problem.dr - 5.0 / 6638.137) < 1e-15);
}

TEST_CASE("bad configuration values name the key and what is allowed", "[config][errors]") {
  CHECK(message_of([] { io::normalise_layer({{"tdd", 3.0}}, "config"); }).rfind("config.tdd: unknown key", 0) == 0);
  CHECK(message_of([] { io::normalise_layer({{"td", "fast"}}, "config"); }) == "config.td: must be a number");
  CHECK(message_of([] { io::resolve({{"bbar", -1.0}}); }) == "bbar: must be a finite number > 0");
  CHECK(message_of([] { io::resolve({{"td", -1.0}}); }) == "td: must be a finite number >= 0");
  CHECK(message_of([] { io::resolve({{"orbits", 0.0}}); }) == "orbits: must be a number in (0, 1e5]");
  CHECK(message_of([] { io::resolve({{"alpha_deg", 90.0}}); }) ==
        "alpha_deg: must be a finite angle with |alpha| < 90 degrees");
  CHECK(message_of([] { io::resolve({{"dr", 1.0}}); }) == "dr: must be a finite number with 0 <= dr < r0 (r0 = 1)");
  CHECK(message_of([] { io::resolve({{"law", "smart"}}); }) == "law: must be sliding or legacy, not 'smart'");
  CHECK(message_of([] { io::normalise_layer({{"band_km", 5.0}, {"dr", 0.001}}, "config"); }) ==
        "config.band_km: conflicts with dr/eth: give the band or the control parameters");
  CHECK(message_of([] { io::read_json_file(kSource + "/tests/data/malformed.json"); })
            .rfind("config: '", 0) == 0);
  CHECK(message_of([] { io::read_legacy_input(kSource + "/tests/data/short.input"); })
            .find("has 8 value lines, expected 9") != std::string::npos);
  CHECK(message_of([] {
          io::normalise_layer({{"spacecraft", {{"mass_kg", 1.0}}}, {"td", 3.0}}, "config");
        }) == "config.td: conflicts with spacecraft: give one or the other");
}
