// orbmaint/io/geo/geo_run.hpp: one `orbmaint geo` run, from its spec to the file and its summary.
//
// The command line prints the summary as text or JSON and the Python module returns it, so both
// run the same sequence: the output checked and locked, the sweep, the selections, the histories
// of the first start's selections at the nominal separation, the file (output_file.hpp) and the
// summary.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "orbmaint/io/geo/study.hpp"

namespace orbmaint::geo {

struct GeoRunRequest {
  std::string out;                  // the HDF5 file
  std::vector<std::string> inputs;  // files the run reads: never to be written over
  int threads = 0;                  // 0: all cores
  bool force = false;               // replace an existing output
};

// Runs the sweep it is given. The Python module releases its interpreter lock there: the sweep
// is the long part and touches no Python object and no HDF5.
using SweepRunner = std::function<void(const std::function<void()>& sweep)>;

// The summary `orbmaint geo --json` prints (geo_summary, with seconds: the sweep's wall time, and
// out). leo::InvalidInput before any work if the output is unusable or exists without `force`.
nlohmann::json run_geo(const GeoStudySpec& spec, const GeoRunRequest& r, const SweepRunner& around_sweep = {});

}  // namespace orbmaint::geo
