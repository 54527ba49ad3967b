// tests/test_config.cpp: configuration layers, the 1994 input file and the dimensional front end.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "json_values.hpp"
#include "orbmaint/io/config.hpp"
#include "orbmaint/io/leo/catalogue.hpp"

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
  from_legacy = io::merge_layers(from_legacy,
                                 {{"alpha_deg", 70.0}, {"dr", 0.001035681}, {"eth", -0.499492695}, {"law", "legacy"}});
  const io::RunSpec a = io::resolve(from_legacy);
  const io::RunSpec b = io::resolve(io::normalise_layer(io::read_json_file(kSource + "/configs/appendix-d.json"), "c"));
  for (const char* k : {"td", "bbar", "pbar", "beta_bar", "alpha_deg", "r0", "m0", "dr", "eth", "orbits",
                        "steps_per_orbit", "print_interval", "law"})
    CHECK(a.resolved.at(k) == b.resolved.at(k));
  // A spacecraft's inputs keep the block (not its conversion): they are a valid run file again.
  const io::RunSpec c =
      io::resolve(io::normalise_layer(io::read_json_file(kSource + "/configs/platform-20t.json"), "c"));
  CHECK(c.inputs.contains("spacecraft"));
  CHECK(!c.inputs.contains("td"));
  CHECK(io::resolve(io::normalise_layer(c.inputs, "again")).resolved == c.resolved);
}

TEST_CASE("a dimensional spacecraft converts with Appendix B", "[config]") {
  // Table 1: B = 150 kg/m^2 is B_bar 2.404e4 with rho_b = 9.400e-10 kg/m^3 and r_b = 6638.137 km
  // (docs/model.md section 4: B_bar = 2.403901513e4 * B/150). Here m/(Cd A) = 150 exactly (m = 19800, A = 60, Cd = 2.2).
  const json nd = io::spacecraft_to_nondimensional({{"mass_kg", 19800.0},
                                                    {"area_m2", 60.0},
                                                    {"cd", 2.2},
                                                    {"thrust_to_drag", 75.0},
                                                    {"isp_s", 1000.0},
                                                    {"rb_km", 6638.137},
                                                    {"rho_b_kg_m3", 9.4e-10},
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
  json with_g0 = {{"mass_kg", 19800.0},     {"area_m2", 60.0},          {"cd", 2.2},
                  {"thrust_to_drag", 75.0}, {"isp_s", 1000.0},          {"rb_km", 6638.137},
                  {"rho_b_kg_m3", 9.4e-10}, {"scale_height_km", 47.17}, {"g0_m_s2", 9.806}};
  CHECK(std::fabs(io::spacecraft_to_nondimensional(with_g0, "s").at("pbar").get<double>() - 0.7902309754) < 1e-6);
  // Thrust in newtons: T = TD * D0 with D0 = rho_b V_b^2 Cd A / 2.
  const double vb = std::sqrt(398600.4418 / 6638.137) * 1e3;
  const double d0 = 0.5 * 9.4e-10 * vb * vb * 2.2 * 60.0;
  const json nd2 = io::spacecraft_to_nondimensional({{"mass_kg", 19800.0},
                                                     {"area_m2", 60.0},
                                                     {"cd", 2.2},
                                                     {"thrust_n", 75.0 * d0},
                                                     {"isp_s", 1000.0},
                                                     {"altitude_km", 260.0},
                                                     {"rho_b_kg_m3", 9.4e-10},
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
  CHECK(s.problem.eth == -0.4995);                  // overridden
  const io::RunSpec t = io::resolve(
      io::merge_layers(io::normalise_layer({{"dr", 0.002}}, "c"), io::normalise_layer({{"band_km", 10.0}}, "f")));
  CHECK(std::fabs(t.problem.dr - 5.0 / 6638.137) < 1e-15);
}

TEST_CASE("bad configuration values name the key and what is allowed", "[config][errors]") {
  CHECK(message_of([] { io::normalise_layer({{"tdd", 3.0}}, "config"); }).rfind("config.tdd: unknown key", 0) == 0);
  CHECK(message_of([] { io::normalise_layer({{"td", "fast"}}, "config"); }) == "config.td: must be a number");
  CHECK(message_of([] { io::resolve({{"bbar", -1.0}}); }) == "bbar: must be a finite number > 0");
  CHECK(message_of([] { io::resolve({{"td", -1.0}}); }) == "td: must be a finite number >= 0");
  CHECK(message_of([] { io::resolve({{"orbits", 0.0}}); }) == "orbits: must be a number in (0, 1e5]");
  CHECK(message_of([] {
          io::resolve({{"alpha_deg", 90.0}});
        }) == "alpha_deg: must be a finite angle with |alpha| < 90 degrees");
  CHECK(message_of([] { io::resolve({{"dr", 1.0}}); }) == "dr: must be a finite number with 0 <= dr < r0 (r0 = 1)");
  CHECK(message_of([] { io::resolve({{"law", "smart"}}); }) == "law: must be sliding or legacy, not 'smart'");
  CHECK(message_of([] {
          io::normalise_layer({{"band_km", 5.0}, {"dr", 0.001}}, "config");
        }) == "config.band_km: conflicts with dr/eth: give the band or the control parameters");
  CHECK(message_of([] { io::read_json_file(kSource + "/tests/data/malformed.json"); }).rfind("config: '", 0) == 0);
  CHECK(message_of([] {
          io::read_legacy_input(kSource + "/tests/data/short.input");
        }).find("has 8 value lines, expected 9") != std::string::npos);
  CHECK(message_of([] {
          io::normalise_layer({{"spacecraft", {{"mass_kg", 1.0}}}, {"td", 3.0}}, "config");
        }) == "config.td: conflicts with spacecraft: give one or the other");
}

TEST_CASE("run files are read strictly: one object, each key once, numbers in range", "[config][errors]") {
  const auto parse = [](const std::string& text) {
    return message_of([&] { io::parse_json_object(text, "config", "'f.json'"); });
  };
  CHECK(parse(R"({"td": 1e400})") ==
        "config.td: a number in 'f.json' is out of range (numbers must be finite doubles, |x| < 1.8e308)");
  CHECK(parse(R"({"grid": {"td": [1, -1e400]}})") ==
        "config.grid.td[1]: a number in 'f.json' is out of range (numbers must be finite doubles, |x| < 1.8e308)");
  CHECK(parse(R"({"td": 75} x)") ==
        "config: 'f.json' has text after its JSON object (byte 12): it must hold one object only");
  CHECK(parse(R"({"td": 75, "td": 76})") ==
        "config.td: appears twice in one object of 'f.json' (each key may be given once)");
  CHECK(parse(R"({"spacecraft": {"cd": 2, "cd": 2}})") ==
        "config.spacecraft.cd: appears twice in one object of 'f.json' (each key may be given once)");
  CHECK(parse("[1, 2]") == "config: 'f.json' must hold a JSON object {...}, not an array");
  CHECK(parse(std::string("{}\0{\"td\": 1}", 12)) ==
        "config: 'f.json' holds a NUL byte (byte 3): a run file is JSON text");
  // The same key in two different objects is not a duplicate.
  CHECK(parse(R"({"a": {"x": 1}, "b": {"x": 2}, "c": [{"x": 1}, {"x": 2}]})") == "(no error)");
}

TEST_CASE("typed values name the key and the allowed values", "[config][errors]") {
  CHECK(message_of([] { io::json_integer(1.5, "max_steps", 1, leo::kMaxBudget); }) ==
        "max_steps: must be a whole number in [1, 1e12]");
  CHECK(io::json_integer(1e8, "max_steps", 1, leo::kMaxBudget) == 100'000'000);  // the help's own notation
  CHECK(message_of([] { io::json_integer(1e13, "max_steps", 1, leo::kMaxBudget); }) ==
        "max_steps: must be a whole number in [1, 1e12]");
  CHECK(message_of([] {
          io::json_choice(3, "config.propagator", {"kepler", "rk4"});
        }) == "config.propagator: must be a string: kepler or rk4");
  CHECK(message_of([] {
          io::json_choice("rk45", "integrator", {"dopri5", "rk4", "taylor"});
        }) == "integrator: must be dopri5, rk4 or taylor, not 'rk45'");
  CHECK(message_of([] { io::normalise_layer({{"rb_km", -1.0}}, io::kCommandLine); }) == "--rb-km: must be > 0");
  CHECK(message_of([] {
          io::normalise_layer({{"max_steps", 0}}, "config");
        }) == "config.max_steps: must be a whole number in [1, 1e12]");
  CHECK(message_of([] {
          io::normalise_layer({{"law", 1}}, "config");
        }) == "config.law: must be a string: sliding or legacy");
}

TEST_CASE("accepted values are bounded by what can run", "[config][errors]") {
  // 50 orbits every 1e-12 orbits would be 5e13 series records.
  CHECK(message_of([] {
          io::resolve({{"print_interval", 1e-12}});
        }) == "print_interval: gives more than 1e6 series records (orbits / print_interval must be at most 1e6)");
  CHECK(message_of([] {
          io::resolve({{"law", "legacy"}, {"orbits", 1.0}, {"print_interval", 1e-5}});
        }) == "print_interval: must be at least half a step (0.5 / steps_per_orbit orbits) with the legacy law");
  // Three axes of 1000 values each pass the per-axis limit; their product does not.
  const json axis = {{"start", 1}, {"stop", 1000}, {"step", 1}};
  CHECK(message_of([&] {
          leo::read_catalogue_spec(
              {{"grid", {{"td", axis}, {"bbar", axis}, {"pbar", axis}}}, {"bands", {{"dr", {0.001}}}}}, "config");
        }) == "config.grid: gives 1000 x 1000 x 1000 configurations: at most 1e6 configurations in one catalogue");
  // 1e6 configurations pass; with 1001 bands the points do not.
  const json bands = {{"start", 0}, {"stop", 0.01}, {"step", 1e-5}};
  CHECK(message_of([&] {
          leo::read_catalogue_spec({{"grid", {{"td", axis}, {"bbar", axis}, {"pbar", {1.0}}}}, {"bands", {{"dr", bands}}}},
                                   "config");
        }) == "config.grid: gives 1000 x 1000 x 1 configurations x 1001 bands: at most 1e9 points in one catalogue");
}

TEST_CASE("the ordered-band line: E_th = -1/(2(1+dr)), the energy of the circle at 1 + dr", "[config]") {
  // -mu/(2a) with a = 1 + dr, evaluated by hand for dr = 0.001035681 (the Appendix D control):
  // -1/2.002071362 = -0.49948269526...
  CHECK(std::fabs(leo::eth_for_dr(0.001035681) - (-0.4994826953)) < 1e-10);
  CHECK(leo::control_for_band_km(13.75, 6638.137).eth == leo::eth_for_dr((13.75 / 2.0) / 6638.137));
}

TEST_CASE("a range of short decimals holds the doubles nearest its decimal values", "[config]") {
  // The dense catalogue's bands: 50 km down to 0 by 0.025 km. Interpolating gave 17.950000000000003
  // (and 543 other values an ulp or so off), so a reader selecting band 17.95 found nothing. The
  // expected values are parsed from decimal text by the C library, independently of the range code.
  const std::vector<double> bands = io::json_values({{"start", 50}, {"stop", 0}, {"step", 0.025}}, "b");
  REQUIRE(bands.size() == 2001);
  for (std::size_t k = 0; k < bands.size(); ++k) {
    const long thousandths = 50000 - 25 * static_cast<long>(k);
    char text[32];
    std::snprintf(text, sizeof text, "%ld.%03ld", thousandths / 1000, thousandths % 1000);
    INFO(text);
    CHECK(bands[k] == std::strtod(text, nullptr));
  }
  CHECK(std::count(bands.begin(), bands.end(), 17.95) == 1);
  // Upwards, with negative values and a step finer than the ends.
  CHECK(io::json_values({{"start", -0.3}, {"stop", 0.3}, {"step", 0.1}}, "x") ==
        std::vector<double>{-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3});
  // A step that is no short decimal falls back to interpolation, exact at both ends.
  const std::vector<double> thirds = io::json_values({{"start", 0}, {"stop", 1}, {"step", 1.0 / 3.0}}, "x");
  REQUIRE(thirds.size() == 4);
  CHECK(thirds.front() == 0.0);
  CHECK(thirds.back() == 1.0);
  CHECK(thirds[1] == 1.0 / 3.0);
}
