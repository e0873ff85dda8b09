#include "furrow/io/outputs.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "furrow/core/angles.h"

namespace furrow {
namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string Quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          o += buf;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("cannot open '" + path + "' for writing");
  f << text;
  f.close();
  if (!f) throw std::runtime_error("failed writing '" + path + "'");
}

}  // namespace

void WriteTraceCsv(const std::string& path, const LegoTractorResult& r) {
  std::string out = kTraceHeader;
  out += '\n';
  out.reserve(r.trace.size() * 200 + 100);
  char buf[512];
  for (const TraceRow& row : r.trace) {
    std::snprintf(buf, sizeof(buf),
                  "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                  "%.17g,%ld\n",
                  row.t_s, row.x_m, row.y_m, row.yaw_rad, row.speed_mps,
                  row.steer_rad, row.xte_m, row.speed_cmd_mps,
                  row.steer_cmd_rad, row.distance_m, row.segment);
    out += buf;
  }
  WriteFile(path, out);
}

void WriteSummaryJson(const std::string& path, const LoadedScenario& loaded,
                      const LegoTractorResult& r) {
  const RunSummary& s = r.run;
  std::ostringstream j;
  j << "{\n";
  j << "  \"status\": " << Quote(s.ok() ? "ok" : "failed") << ",\n";
  j << "  \"end_reason\": " << Quote(RunStatusName(s.status)) << ",\n";
  j << "  \"message\": " << Quote(s.message) << ",\n";
  j << "  \"scenario\": " << Quote(loaded.scenario.name) << ",\n";
  j << "  \"scenario_file\": " << Quote(loaded.scenario_path) << ",\n";
  j << "  \"seed\": " << loaded.scenario.seed << ",\n";
  j << "  \"sim_time_s\": " << Num(ToSeconds(s.end_time_ns)) << ",\n";
  j << "  \"wall_time_s\": " << Num(s.wall_time_s) << ",\n";
  j << "  \"realtime_factor\": " << Num(s.realtime_factor()) << ",\n";
  j << "  \"distance_m\": " << Num(r.distance_m) << ",\n";
  j << "  \"route_length_m\": " << Num(r.route_length_m) << ",\n";
  j << "  \"route_complete\": " << (r.route_complete ? "true" : "false")
    << ",\n";
  j << "  \"xte_samples\": " << r.xte.samples << ",\n";
  j << "  \"xte_mean_m\": " << Num(r.xte.mean_m()) << ",\n";
  j << "  \"xte_rms_m\": " << Num(r.xte.rms_m()) << ",\n";
  j << "  \"xte_max_m\": " << Num(r.xte.max_abs_m) << ",\n";
  j << "  \"instants\": " << s.instants << ",\n";
  j << "  \"task_firings\": " << s.firings << ",\n";
  j << "  \"input_changes\": " << s.input_changes << ",\n";
  j << "  \"state_events\": " << s.state_events << ",\n";
  const IntegratorStats& st = s.integrator;
  j << "  \"integrator\": {\n";
  j << "    \"steps\": " << st.steps << ",\n";
  j << "    \"rhs_evals\": " << st.rhs_evals << ",\n";
  j << "    \"jac_evals\": " << st.jac_evals << ",\n";
  j << "    \"error_test_failures\": " << st.error_test_failures << ",\n";
  j << "    \"nonlinear_conv_failures\": " << st.nonlinear_conv_failures
    << ",\n";
  j << "    \"root_evals\": " << st.root_evals << ",\n";
  j << "    \"roots_found\": " << st.roots_found << ",\n";
  j << "    \"reinits\": " << st.reinits << "\n";
  j << "  },\n";
  j << "  \"design_parameters\": {";
  bool first = true;
  const DesignParameters params = loaded.scenario.design_parameters();
  for (const auto& [k, v] : params.values()) {
    j << (first ? "\n" : ",\n") << "    " << Quote(k) << ": " << Num(v);
    first = false;
  }
  j << "\n  }\n";
  j << "}\n";
  WriteFile(path, j.str());
}

std::string HumanSummary(const LoadedScenario& loaded,
                         const LegoTractorResult& r) {
  const RunSummary& s = r.run;
  char buf[1024];
  std::snprintf(
      buf, sizeof(buf),
      "scenario      %s (seed %llu)\n"
      "status        %s (%s)%s%s\n"
      "simulated     %.3f s in %.3f s wall (real-time factor %.1f)\n"
      "route         %s, %.3f m driven of %.3f m planned\n"
      "cross-track   mean %.4f m, rms %.4f m, max %.4f m over %ld samples\n"
      "integrator    %ld steps, %ld rhs evals, %ld re-inits, %ld error-test "
      "fails\n",
      loaded.scenario.name.c_str(),
      static_cast<unsigned long long>(loaded.scenario.seed),
      s.ok() ? "ok" : "FAILED", RunStatusName(s.status),
      s.message.empty() ? "" : ": ", s.message.c_str(),
      ToSeconds(s.end_time_ns), s.wall_time_s, s.realtime_factor(),
      r.route_complete ? "complete" : "not complete", r.distance_m,
      r.route_length_m, r.xte.mean_m(), r.xte.rms_m(), r.xte.max_abs_m,
      r.xte.samples, s.integrator.steps, s.integrator.rhs_evals,
      s.integrator.reinits, s.integrator.error_test_failures);
  return buf;
}

}  // namespace furrow
