#pragma once
// The learning curves of a training run (curves.png): goal success at the world's radius and at
// the looser radii, closest approach, highway arrival and the world model's imagination
// fidelity, against frames and against wall minutes. No torch.
#include <string>
#include <vector>

#include "dr_strategy/core/eval_report.hpp"
#include "dr_strategy/core/types.hpp"

namespace drs::core {

/// One evaluation during a run (a line of RUN/evals.jsonl).
struct EvalPoint {
  double frames = 0, wall_s = 0;
  double success = 0;               ///< by the world's rule
  std::vector<double> within;       ///< per EvalReport::radii(): closest approach below it
  double closest = 0;               ///< mean closest approach (world units)
  double highway_arrival = 0;       ///< share of highway trials that arrived (NaN: none began with it)
};

/// One fidelity measurement during a run (the fidelity/ lines of RUN/metrics.jsonl).
struct FidelityPoint {
  double frames = 0, wall_s = 0;
  double floor = 0, pos_k5 = 0, pos_k15 = 0;  ///< pose error (world units) of the probe and of imagined states
};

/// What curves.png draws of one run.
struct RunCurves {
  std::string label;  ///< the run directory's name
  std::vector<EvalPoint> evals;
  std::vector<FidelityPoint> fidelity;
};

/// Appends one evaluation to RUN/evals.jsonl (one JSON object per line, flushed).
void appendEvalPoint(const std::string& run, double frames, double wall_s, const EvalReport& report);
/// Reads RUN/evals.jsonl and the fidelity lines of RUN/metrics.jsonl. Missing files give empty
/// series; a line that does not parse (a run killed while writing) is skipped. Throws
/// InvalidInput if `run` is not a directory.
RunCurves loadCurves(const std::string& run);
/// Two rows of four charts (x: frames, then wall minutes): success (by the world's rule, and
/// within 0.5 and 1.0), closest approach, highway arrival, imagined pose error (k = 5, k = 15
/// and the probe floor). A colour per measure; the first run is drawn solid, the others dashed.
Image drawCurves(const std::vector<RunCurves>& runs);
/// drawCurves into a PNG at `path` (written whole or not at all).
void writeCurves(const std::vector<RunCurves>& runs, const std::string& path);

}  // namespace drs::core
