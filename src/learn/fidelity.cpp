#include "dr_strategy/learn/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "dr_strategy/core/image.hpp"
#include "dr_strategy/core/plot.hpp"

namespace drs::learn {

std::vector<std::uint64_t> fidelityStarts(const ReplayRange& held, int length, int n) {
  std::vector<std::uint64_t> ok;
  if (!held.buffer || held.end < held.begin + static_cast<std::uint64_t>(length) || n < 1) return ok;
  // Candidate windows; a window is usable if no episode starts inside it (the model would reset).
  const std::uint64_t last = held.end - length;
  std::vector<std::uint64_t> good;
  std::uint64_t next_first = ~0ull;  // first is_first strictly after s, scanning backwards
  for (std::uint64_t g = held.end; g-- > held.begin;) {
    if (g <= last && (next_first == ~0ull || next_first >= g + length)) good.push_back(g);
    if (held.buffer->isFirst(g)) next_first = g;
  }
  std::reverse(good.begin(), good.end());
  if (good.empty()) return ok;
  const std::size_t m = std::min<std::size_t>(good.size(), static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < m; ++i) ok.push_back(good[m == 1 ? 0 : i * (good.size() - 1) / (m - 1)]);
  ok.erase(std::unique(ok.begin(), ok.end()), ok.end());
  return ok;
}

namespace {

std::string num(double v, int prec = 4) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(prec) << v;
  return s.str();
}

}  // namespace

std::string fidelityTable(const FidelityResult& r) {
  std::ostringstream o;
  o << std::fixed;
  o << "   k | image MSE model | copy-last | pose error | heading err | true move | share\n";
  o << "   0 | " << std::setw(15) << std::setprecision(5) << r.recon_mse << " |         - | ";
  if (r.has_pose)
    o << std::setw(10) << std::setprecision(3) << r.floor_pos << " | " << std::setw(7) << std::setprecision(1)
      << r.floor_yaw_deg << " deg |         - |     - (reconstruction; probe floor)\n"
      << "goal |               - |         - | " << std::setw(10) << std::setprecision(3) << r.goal_pos
      << " |           - |         - |     - (the frame alone, as a goal image)\n";
  else
    o << "         - |           - |         - |     - (reconstruction)\n";
  for (const auto& x : r.rows) {
    o << std::setw(4) << x.k << " | " << std::setw(15) << std::setprecision(5) << x.mse_model << " | " << std::setw(9)
      << x.mse_copy << " | ";
    if (r.has_pose)
      o << std::setw(10) << std::setprecision(3) << x.pos_error << " | " << std::setw(7) << std::setprecision(1)
        << x.yaw_error_deg << " deg | " << std::setw(9) << std::setprecision(3) << x.true_move << " | " << std::setw(4)
        << std::setprecision(0) << 100 * x.share << "%\n";
    else
      o << "         - |           - |         - |     -\n";
  }
  return o.str();
}

std::string fidelityJson(const FidelityResult& r, const std::map<std::string, std::string>& info) {
  std::ostringstream o;
  o << "{";
  for (const auto& [k, v] : info) o << "\"" << k << "\": \"" << v << "\", ";
  o << "\"sequences\": " << r.sequences << ", \"probe_states\": " << r.probe_states
    << ", \"has_pose\": " << (r.has_pose ? "true" : "false") << ", \"floor_pos\": " << num(r.floor_pos)
    << ", \"floor_yaw_deg\": " << num(r.floor_yaw_deg) << ", \"goal_pos\": " << num(r.goal_pos) << ", \"recon_mse\": " << num(r.recon_mse) << ", \"rows\": [";
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const auto& x = r.rows[i];
    o << (i ? ", " : "") << "{\"k\": " << x.k << ", \"mse_model\": " << num(x.mse_model) << ", \"mse_copy\": "
      << num(x.mse_copy);
    if (r.has_pose)
      o << ", \"pos_error\": " << num(x.pos_error) << ", \"yaw_error_deg\": " << num(x.yaw_error_deg)
        << ", \"true_move\": " << num(x.true_move) << ", \"share\": " << num(x.share);
    o << "}";
  }
  o << "]}\n";
  return o.str();
}

core::Image fidelityPlot(const FidelityResult& r, const std::string& title) {
  std::vector<double> ks;
  for (const auto& x : r.rows) ks.push_back(x.k);
  auto column = [&](double FidelityRow::*f) {
    std::vector<double> v;
    for (const auto& x : r.rows) v.push_back(x.*f);
    return v;
  };
  auto series = [&](const std::string& label, std::vector<double> x, std::vector<double> y, int colour, bool dashed) {
    core::PlotSeries s;
    s.label = label;
    s.x = std::move(x);
    s.y = std::move(y);
    core::paletteColour(colour, s.rgb);
    s.dashed = dashed;
    return s;
  };
  std::vector<core::Image> charts;
  {
    core::PlotSpec p;
    p.title = title + ": image MSE";
    p.xlabel = "imagined steps k";
    p.series = {series("model", ks, column(&FidelityRow::mse_model), 0, false),
                series("copy last frame", ks, column(&FidelityRow::mse_copy), 7, true)};
    charts.push_back(core::linePlot(p));
  }
  if (r.has_pose) {
    core::PlotSpec p;
    p.title = "pose error (world units)";
    p.xlabel = "imagined steps k";
    std::vector<double> k0 = ks, e0 = column(&FidelityRow::pos_error), m0 = column(&FidelityRow::true_move);
    k0.insert(k0.begin(), 0.0);
    e0.insert(e0.begin(), r.floor_pos);
    m0.insert(m0.begin(), 0.0);
    p.series = {series("imagined (k=0: probe floor)", k0, e0, 0, false), series("true move", k0, m0, 7, true)};
    charts.push_back(core::linePlot(p));
    core::PlotSpec q;
    q.title = "share of the true move reproduced";
    q.xlabel = "imagined steps k";
    std::vector<double> share = column(&FidelityRow::share);
    for (auto& v : share) v *= 100;
    q.series = {series("share %", ks, share, 2, false)};
    charts.push_back(core::linePlot(q));
    core::PlotSpec h;
    h.title = "heading error (degrees)";
    h.xlabel = "imagined steps k";
    std::vector<double> y0 = column(&FidelityRow::yaw_error_deg);
    y0.insert(y0.begin(), r.floor_yaw_deg);
    h.series = {series("imagined (k=0: probe floor)", k0, y0, 3, false)};
    charts.push_back(core::linePlot(h));
  }
  std::vector<core::Image> parts{core::hconcat(charts)};
  if (!r.strip.empty()) {
    const int up = std::max(1, 96 / std::max(1, r.strip.front().width));
    std::vector<core::Image> tiles;
    for (const auto& im : r.strip) tiles.push_back(core::upscaleNearest(im, up));
    parts.push_back(core::tile(tiles, r.strip_cols));
  }
  return core::vconcat(parts);
}

void addFidelityMetrics(const FidelityResult& r, const std::vector<int>& ks, std::map<std::string, double>& m) {
  for (const auto& x : r.rows) {
    if (std::find(ks.begin(), ks.end(), x.k) == ks.end()) continue;
    const std::string k = std::to_string(x.k);
    m["fidelity/mse_k" + k] = x.mse_model;
    m["fidelity/copy_k" + k] = x.mse_copy;
    if (r.has_pose) {
      m["fidelity/pos_k" + k] = x.pos_error;
      m["fidelity/share_k" + k] = x.share;
    }
  }
  m["fidelity/recon"] = r.recon_mse;
  if (r.has_pose) {
    m["fidelity/floor"] = r.floor_pos;
    m["fidelity/goal"] = r.goal_pos;
  }
}

}  // namespace drs::learn
