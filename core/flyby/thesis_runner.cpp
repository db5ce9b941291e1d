#include "core/flyby/thesis_runner.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/frames/geodetic.h"

namespace ogns {

std::vector<ThesisPrediction> runThesisPredictor(const ItrfEphemeris& eph, const std::vector<Target>& targets,
                                                 const Instant& start, const Instant& stop, double step_s,
                                                 const ThesisPredictorConfig& config, ThesisRunStats* stats) {
  if (!(step_s > 0.0) || !(start < stop)) {
    throw Error(ErrorCode::kInvalidArgument, "thesis predictor run needs step > 0 and start < stop",
                {.field = "step", .expected = "> 0", .got = std::to_string(step_s)});
  }
  std::vector<ThesisPredictor> pred;
  pred.reserve(targets.size());
  for (const Target& t : targets) pred.emplace_back(t, config);
  const auto n = static_cast<std::size_t>(std::floor((stop - start).toSeconds() / step_s + 1e-9)) + 1;
  constexpr std::size_t kChunk = 4096;  // states per ephemeris call (SGP4 batch propagation)
  std::vector<Instant> t(kChunk);
  std::vector<StateItrf> s(kChunk);
  for (std::size_t i0 = 0; i0 < n; i0 += kChunk) {
    const std::size_t m = std::min(kChunk, n - i0);
    for (std::size_t j = 0; j < m; ++j) t[j] = start + Duration::seconds(static_cast<double>(i0 + j) * step_s);
    eph.statesAt(t.data(), m, s.data());
    for (std::size_t j = 0; j < m; ++j) {
      const Geodetic g = itrfToGeodetic(s[j].r_m);
      for (ThesisPredictor& p : pred) p.step(t[j], g);
    }
  }
  std::vector<ThesisPrediction> out;
  std::size_t crossings = 0;
  for (std::size_t k = 0; k < pred.size(); ++k) {
    crossings += pred[k].coarseEvents().size();
    for (const PredictedFlyby& f : pred[k].predictions()) {
      ThesisPrediction tp;
      tp.pass.target = k;
      tp.pass.rise = f.rise;
      tp.pass.set = f.set;
      tp.pass.culmination = f.rise + (f.set - f.rise) * 0.5;
      tp.predicted_at = f.predicted_at;
      tp.ascending = f.ascending;
      out.push_back(tp);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const ThesisPrediction& a, const ThesisPrediction& b) { return a.pass.rise < b.pass.rise; });
  if (stats) {
    stats->steps = n;
    stats->coarse_events = crossings;
  }
  return out;
}

std::vector<Pass> passesOf(const std::vector<ThesisPrediction>& predictions) {
  std::vector<Pass> out;
  out.reserve(predictions.size());
  for (const ThesisPrediction& p : predictions) out.push_back(p.pass);
  return out;
}

}  // namespace ogns
