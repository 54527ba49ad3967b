// orbmaint/io/leo/lookup_request.hpp: one `orbmaint lookup` query, from its request to its answer as JSON.
//
// The command line (apps/cmd_lookup.cpp) prints this answer as text or JSON and the Python module
// returns it, so both give the same numbers, keys and messages. A grid configuration is answered
// from the catalogue (PCHIP along dr; `verify` and `refine` simulate); any other spacecraft by
// simulating it (lookup_by_simulation), with the catalogue's interpolated estimates as extra scan
// points, listed beside the answer.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "orbmaint/io/leo/catalogue.hpp"
#include "orbmaint/io/leo/lookup.hpp"

namespace orbmaint::leo {

// Exactly one of label, td/bbar/pbar and spacecraft identifies the spacecraft (the front ends
// check that, in their own parameter names).
struct LookupRequest {
  std::string label;                                  // a configuration of the catalogue ("234"), or
  double td = 0, bbar = 0, pbar = 0;                  // its nondimensional parameters, or
  std::string spacecraft_file;                        // a simulate run file, or
  nlohmann::json spacecraft;                          // its contents (null when not given)
  double band = 0;                                    // the actual band (ACTBAND) asked for,
  bool band_in_km = false;                            // in km (with the catalogue's r_b) instead of r_b
  std::string band_param = "band";                    // the parameter that gave it, for messages
  long scan_points = 0;                               // off the grid: settings scanned (0: kScanPoints)
  bool verify = false, refine = false;                // on the grid: simulate each answer
  // A mission catalogue, on the grid: answer from the settled band instead of a horizon (the
  // catalogue as load_settled gives it), and keep only settings whose band stays within the
  // request and whose propellant lasts through mission_orbits (0: no such filter).
  bool settled = false;
  double mission_orbits = 0;
};

// A request's spacecraft, resolved and checked before the catalogue is read, so that bad input
// is refused before any file is opened.
struct LookupSpacecraft {
  double td = 0, bbar = 0, pbar = 0;
  bool dimensional = false;  // given as a dimensional spacecraft block: results also in kg, days
  double mass_kg = 0, tb_s = 0;
  nlohmann::json file_constants;  // the spacecraft file's beta_bar, alpha_deg, rb_km (null: no file)
};

// Checks the band and scan resolution and resolves the spacecraft; leo::InvalidInput naming the
// parameter otherwise.
LookupSpacecraft lookup_spacecraft(const LookupRequest& q);

// The index of the catalogue configuration the request names (its label, or parameters equal to
// a configuration's to 1e-12), or spec.n_config() off the grid. A label sets sc's parameters;
// an unknown label is leo::InvalidInput.
std::size_t grid_configuration(const CatalogueSpec& spec, const LookupRequest& q, LookupSpacecraft& sc);

// The catalogue a request answers from, opened (Catalogue::open: no point values read yet):
// `horizon_orbits` as Catalogue::open takes it or, with `settled`, the settled band
// (settled_actband) of every point as its ACTBAND (a point that did not settle is not ok; fuel
// and the rest are the last horizon's). InvalidInput for a settled answer from a catalogue
// without settle detection, or together with a horizon.
Catalogue load_lookup_catalogue(const std::string& path, double horizon_orbits, bool settled);

// The configurations a request's answer reads: the one it names on the grid, the grid_cell of
// an off-grid spacecraft (InvalidInput outside the grid), none where lookup() refuses the request
// anyway (an off-grid --settled or --mission-orbits). Read them with Catalogue::read before lookup().
// InvalidInput, too, for a spacecraft file that differs from the catalogue in what it fixes.
std::vector<std::size_t> lookup_configurations(const CatalogueSpec& spec, const LookupRequest& q, LookupSpacecraft sc);

// The answer, as `orbmaint lookup --json` prints it. `catalogue_path` is reported as given. On a
// mission catalogue each grid solution is re-simulated once to the last horizon (one trajectory
// gives every horizon exactly): its band at each horizon, its settle values, when its propellant
// runs out, and whether its band grows past the request after the horizon answered from.
nlohmann::json lookup(const Catalogue& cat, const LookupTable& table, const std::string& catalogue_path,
                      const LookupRequest& q, LookupSpacecraft sc);

}  // namespace orbmaint::leo
