#include "dr_strategy/core/curves.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "dr_strategy/core/error.hpp"
#include "dr_strategy/core/image.hpp"
#include "dr_strategy/core/plot.hpp"
#include "dr_strategy/core/run_dir.hpp"

namespace drs::core {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// A number of a JSON line; metrics.jsonl writes -1e30 for a value that was not finite.
double number(const Json& j, const char* key) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return kNaN;
  const double v = it->get<double>();
  return v < -1e29 ? kNaN : v;
}

template <class F>
void forEachLine(const std::string& path, F&& f) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object()) continue;  // a line cut short by a crash
    f(j);
  }
}

PlotSeries series(const std::string& label, int colour, bool dashed) {
  PlotSeries s;
  s.label = label;
  paletteColour(colour, s.rgb);
  s.dashed = dashed;
  return s;
}

std::string radiusText(double r) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", r);
  return b;
}

}  // namespace

void appendEvalPoint(const std::string& run, double frames, double wall_s, const EvalReport& report) {
  Json j;
  j["frames"] = frames;
  j["wall_s"] = wall_s;
  j["starts"] = report.starts();
  j["success"] = report.successRate();
  j["radii"] = EvalReport::radii();
  j["within"] = report.withinShares();
  j["closest"] = report.meanClosest();
  const double arrival = report.highwayArrivalShare();
  if (std::isfinite(arrival)) j["highway_arrival"] = arrival;
  const std::string path = RunDirectory(run).evalsPath();
  std::ofstream out(path, std::ios::app);
  out << j.dump() << "\n";
  out.flush();
  if (!out) throw DataError(path + ": cannot append");
}

RunCurves loadCurves(const std::string& run) {
  if (!fs::is_directory(run)) throw InvalidInput(run + ": not a run directory");
  RunCurves c;
  c.label = fs::path(run).lexically_normal().filename().string();
  if (c.label.empty() || c.label == ".") c.label = fs::path(run).lexically_normal().parent_path().filename().string();
  forEachLine(RunDirectory(run).evalsPath(), [&](const Json& j) {
    if (j.value("starts", std::string("world")) != "world") return;  // near-start evaluations are another rung
    EvalPoint p;
    p.frames = number(j, "frames");
    p.wall_s = number(j, "wall_s");
    p.success = number(j, "success");
    p.closest = number(j, "closest");
    p.highway_arrival = number(j, "highway_arrival");
    if (j.contains("within") && j["within"].is_array())
      for (const auto& w : j["within"]) p.within.push_back(w.is_number() ? w.get<double>() : kNaN);
    c.evals.push_back(p);
  });
  forEachLine(RunDirectory(run).metricsPath(), [&](const Json& j) {
    if (!j.contains("fidelity/pos_k15")) return;
    FidelityPoint p;
    p.frames = number(j, "frames");
    p.wall_s = number(j, "wall_s");
    p.floor = number(j, "fidelity/floor");
    p.pos_k5 = number(j, "fidelity/pos_k5");
    p.pos_k15 = number(j, "fidelity/pos_k15");
    c.fidelity.push_back(p);
  });
  return c;
}

Image drawCurves(const std::vector<RunCurves>& runs) {
  std::vector<Image> rows;
  for (int by_minutes = 0; by_minutes < 2; ++by_minutes) {
    const std::string xl = by_minutes ? "wall minutes" : "frames";
    auto x = [&](double frames, double wall_s) { return by_minutes ? wall_s / 60.0 : frames; };
    PlotSpec success{"goal success", xl, "share of trials", {}};
    PlotSpec closest{"closest approach to the goal", xl, "world units, mean over goals", {}};
    PlotSpec arrival{"highway arrival", xl, "share of highway trials", {}};
    PlotSpec fidelity{"imagined pose error", xl, "world units", {}};
    for (size_t r = 0; r < runs.size(); ++r) {
      // A colour per measure; the first run solid, the others dashed, each named in the legend.
      const RunCurves& c = runs[r];
      const bool dashed = r > 0;
      const std::string name = runs.size() > 1 ? c.label + ": " : "";
      std::vector<PlotSeries> rates{series(name + "world's rule", 0, dashed)};
      for (size_t k = 0; k < EvalReport::radii().size(); ++k)
        rates.push_back(series(name + "within " + radiusText(EvalReport::radii()[k]), 1 + static_cast<int>(k), dashed));
      PlotSeries cl = series(name + "closest", 0, dashed), ar = series(name + "arrived", 0, dashed);
      for (const EvalPoint& p : c.evals) {
        const double xv = x(p.frames, p.wall_s);
        rates[0].x.push_back(xv), rates[0].y.push_back(p.success);
        for (size_t k = 1; k < rates.size(); ++k)
          rates[k].x.push_back(xv), rates[k].y.push_back(k - 1 < p.within.size() ? p.within[k - 1] : kNaN);
        cl.x.push_back(xv), cl.y.push_back(p.closest);
        ar.x.push_back(xv), ar.y.push_back(p.highway_arrival);
      }
      for (auto& s : rates) success.series.push_back(s);
      closest.series.push_back(cl);
      arrival.series.push_back(ar);
      PlotSeries k15 = series(name + "k=15", 0, dashed), k5 = series(name + "k=5", 1, dashed),
                 floor = series(name + "probe floor", 7, dashed);
      for (const FidelityPoint& p : c.fidelity) {
        const double xv = x(p.frames, p.wall_s);
        k15.x.push_back(xv), k15.y.push_back(p.pos_k15);
        k5.x.push_back(xv), k5.y.push_back(p.pos_k5);
        floor.x.push_back(xv), floor.y.push_back(p.floor);
      }
      fidelity.series.push_back(k15);
      fidelity.series.push_back(k5);
      fidelity.series.push_back(floor);
    }
    rows.push_back(hconcat({linePlot(success), linePlot(closest), linePlot(arrival), linePlot(fidelity)}));
  }
  return vconcat(rows);
}

void writeCurves(const std::vector<RunCurves>& runs, const std::string& path) {
  const std::string tmp = path + ".tmp.png";
  savePng(drawCurves(runs), tmp);
  fs::rename(tmp, path);
}

}  // namespace drs::core
