// src/json_values.hpp: reading run files. Strict JSON text, typed values and grids, and the run
// settings that the simulate run file and the catalogue run file share, with every error an
// leo::InvalidInput naming the key ("<where>.<key>") and what it may be.
//
// The three run files (simulate, catalogue, GEO study) are read with these functions only, so a
// key means the same and is checked the same way wherever it appears.
#pragma once

#include <initializer_list>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "orbmaint/leo/problem.hpp"

namespace orbmaint::io {

// The text of a run file as one JSON object: nothing but white space after it, every key once in
// its object, every number within the range of a double. `param` names the input in the message,
// `source` describes where the text came from ("'f.json'").
nlohmann::json parse_json_object(const std::string& text, const std::string& param, const std::string& source);

// `where` for the settings of the command line: their keys are named as the flags that set them.
inline constexpr const char* kCommandLine = "--";

// "<where>.<key>"; just the key when where is empty (a Python keyword argument); the flag,
// "--max-steps", when where is kCommandLine.
std::string key_path(const std::string& where, const std::string& key);

// Checks that no value of a list (read from key `where`) repeats an earlier one: a repeated
// coordinate would make two points of one. InvalidInput("<where>[i]", "repeats <key>[k] (v): ...").
void require_distinct(const std::vector<double>& values, const std::string& where);

// Checks that v is an object whose keys are all in `allowed` (the message lists them).
void check_keys(const nlohmann::json& v, const std::string& where, const std::set<std::string>& allowed);

// A finite number; otherwise InvalidInput(where, ...).
double json_number(const nlohmann::json& v, const std::string& where);
// A finite number > 0.
double json_positive(const nlohmann::json& v, const std::string& where);
// A whole number in [lo, hi], written as an integer or as a number like 1e8.
long json_integer(const nlohmann::json& v, const std::string& where, long lo, long hi);
std::string json_string(const nlohmann::json& v, const std::string& where);
bool json_boolean(const nlohmann::json& v, const std::string& where);
// A string that is one of `choices`.
std::string json_choice(const nlohmann::json& v, const std::string& where, std::initializer_list<const char*> choices);

// The most values a grid may have.
inline constexpr double kMaxGridValues = 1e6;

// A grid: a number, a list of numbers, or {"start", "stop", "step"} (inclusive, step > 0 dividing
// stop - start, either direction). A range of short decimals gives the doubles nearest the decimal
// values start + k step (0.025 steps from 50 reach 17.95 itself); others are start + (stop - start)
// k/(n-1), exact at both ends.
std::vector<double> json_values(const nlohmann::json& v, const std::string& where);

// The run settings shared by the simulate and catalogue run files, with their JSON types.
inline const std::set<std::string> kRunSettingNumbers = {"alpha_deg", "beta_bar", "r0",          "m0",
                                                         "orbits",    "tol",      "decay_floor", "steps_per_orbit"};
inline const std::set<std::string> kRunSettingIntegers = {"max_steps", "max_events"};
inline const std::set<std::string> kRunSettingChoices = {"law", "integrator"};

// Reads those of the shared settings that `obj` holds into p and o (types and choices checked here,
// ranges by leo::validate once the run is complete).
void read_run_settings(const nlohmann::json& obj, const std::string& where, leo::Problem& p, leo::Options& o);
// The settings the legacy law would ignore (integrator, tol, decay_floor: the 1994 program takes
// its own fixed RK4 steps) are refused under it rather than dropped. For the merged settings of a
// run, not one layer: a higher layer may change the law.
void refuse_unused_by_legacy_law(const nlohmann::json& obj, const std::string& where, const leo::Options& o);

}  // namespace orbmaint::io
