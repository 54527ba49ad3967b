// src/report.cpp: see report.hpp.
#include "orbmaint/io/report.hpp"

#include <cstdio>
#include <sstream>

namespace orbmaint::io {

nlohmann::json result_to_json(const leo::Result& r, const nlohmann::json& inputs, const nlohmann::json& resolved) {
  return {{"actband", r.actband},
          {"r_min", r.r_min},
          {"r_max", r.r_max},
          {"fuel", r.fuel},
          {"fkt_fuel", r.fkt_fuel},
          {"fuel_over_fkt", r.fkt_fuel > 0 ? r.fuel / r.fkt_fuel : 0.0},
          {"burns", r.burns},
          {"slides", r.slides},
          {"thrust_time", r.thrust_time},
          {"slide_time", r.slide_time},
          {"t_end", r.t_end},
          {"orbits_done", r.t_end / kTwoPi},
          {"steps", r.steps},
          {"rhs_evals", r.rhs_evals},
          {"events", r.events},
          {"status", leo::to_string(r.status)},
          {"inputs", inputs},
          {"resolved", resolved}};
}

std::string result_to_text(const leo::Result& r, const nlohmann::json& in) {
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "orbmaint simulate: law %s%s%s, TD %.6g, B_bar %.10g, p_bar %.10g, alpha %.6g deg, %.6g orbits\n"
                "  control      dr = %.9f  E_th = %.9f  (r_th = %.9f)\n"
                "  ACTBAND      %.10f   (r_min %.10f, r_max %.10f)\n"
                "  fuel         %.10f   FKT fuel %.10f   ratio %.6f\n"
                "  thrusting    %ld burns, %ld slides, thrust time %.6f, slide time %.6f (t_b)\n"
                "  work         %ld steps, %ld rhs evaluations, %ld events\n"
                "  status       %s at t = %.6f (%.4f orbits)\n",
                in.at("law").get<std::string>().c_str(), in.contains("integrator") ? " / " : "",
                in.contains("integrator") ? in.at("integrator").get<std::string>().c_str() : "",
                in.at("td").get<double>(), in.at("bbar").get<double>(), in.at("pbar").get<double>(),
                in.at("alpha_deg").get<double>(), in.at("orbits").get<double>(), in.at("dr").get<double>(),
                in.at("eth").get<double>(), in.at("r_th").get<double>(), r.actband, r.r_min, r.r_max, r.fuel,
                r.fkt_fuel, r.fkt_fuel > 0 ? r.fuel / r.fkt_fuel : 0.0, r.burns, r.slides, r.thrust_time, r.slide_time,
                r.steps, r.rhs_evals, r.events, leo::to_string(r.status), r.t_end, r.t_end / kTwoPi);
  return buf;
}

std::string series_csv(const leo::Result& r) {
  std::ostringstream s;
  s << "orbit,radius,velocity,fuel,energy,sma,ecc,apogee,perigee,period,drag,gamma_deg,thrust,fkt_fuel\n";
  char line[512];
  for (const leo::SeriesRecord& q : r.series) {
    std::snprintf(line, sizeof line,
                  "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", q.orbit,
                  q.radius, q.velocity, q.fuel, q.energy, q.sma, q.ecc, q.apogee, q.perigee, q.period, q.drag,
                  q.gamma_deg, q.thrust, q.fkt_fuel);
    s << line;
  }
  return s.str();
}

std::string arcs_csv(const leo::Result& r) {
  std::ostringstream s;
  s << "orbit_begin,orbit_end,mode\n";
  char line[128];
  for (const leo::ThrustArc& a : r.arcs) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%s\n", a.t_begin / kTwoPi, a.t_end / kTwoPi,
                  a.slide ? "slide" : "burn");
    s << line;
  }
  return s.str();
}

}  // namespace orbmaint::io
