#pragma once
// Carrier-phase arcs and carrier smoothing of pseudoranges (real time, per
// satellite, causal).
//
// Arc (continuous phase tracking) ends — and everything that relies on phase
// continuity restarts — when any of these trips (each counted by reason):
//   - loss-of-lock indicator bit 0 on L1 or L2 (RINEX 3.05 section 5.3.1),
//   - a data gap longer than `max_gap_s`,
//   - dual frequency: the geometry-free phase L1 - L2 [m] departs from its
//     linear prediction from the two previous epochs by more than
//     `gf_threshold_m` (a one-cycle slip moves it by 0.19 m on L1 and 0.24 m
//     on L2; the ionosphere at 10 s sampling moves the second difference by
//     < 0.064 m in 99 % of the GRACE-A epochs),
//   - dual frequency: the Melbourne-Wubbena combination departs from its arc
//     mean by more than max(mw_sigmas * its running standard deviation,
//     mw_min_cycles) wide-lane cycles (catches the equal-size slips on L1
//     and L2 the geometry-free test misses),
//   - single frequency: the code-minus-phase difference jumps by more than
//     `code_phase_threshold_m` between consecutive epochs.
//
// Hatch filter (Hatch 1982, "The synergism of GPS code and carrier
// measurements", 3rd Int. Geodetic Symposium on Satellite Doppler
// Positioning), with the expanding-then-fixed window of N epochs:
//   S_k = P_k / n + (n - 1)/n (S_{k-1} + Phi_k - Phi_{k-1}),   n = min(k, N)
// where P and Phi are a code and a carrier combination with the same
// geometry. The pair decides what the filter does (core/gnss/ionosphere.h):
// P1 with L1 (single frequency; diverges by 2 dI/dt, so N must stay short),
// P1 with the divergence-free phase (keeps the L1 ionosphere, long N
// allowed), or P_IF with L_IF (ionosphere-free, long N allowed). The noise
// of S after n epochs is about sigma_P / sqrt(n) (white code noise).

#include <cmath>
#include <cstdint>

namespace ogns {

struct ArcOptions {
  double max_gap_s = 60.0;            // phase gap that ends an arc [s]
  double gf_threshold_m = 0.15;       // geometry-free jump against its linear prediction [m]
  double mw_sigmas = 5.0;             // Melbourne-Wubbena jump in running standard deviations
  double mw_min_cycles = 3.0;         // ... but never less than this [wide-lane cycles]
  double code_phase_threshold_m = 20.0;  // single frequency: |delta(P - Phi)| between epochs [m]
};

enum ArcBreak : std::uint8_t {
  kArcNew = 1u << 0,        // first epoch of the satellite (or after the solver reset)
  kArcLossOfLock = 1u << 1, // LLI bit 0 set on L1 or L2
  kArcGap = 1u << 2,        // phase missing for longer than max_gap_s
  kArcGeometryFree = 1u << 3,
  kArcMelbourneWubbena = 1u << 4,
  kArcCodePhase = 1u << 5,
  kArcNoPhase = 1u << 6,    // no phase at this epoch (not an arc)
};
inline constexpr int kArcBreakKinds = 7;
const char* arcBreakName(int bit_index);  // "new", "loss_of_lock", ...

// Phase continuity of one satellite.
class SatelliteArc {
 public:
  // One epoch at receiver time t_s [s] with phases in metres (NaN when
  // absent), codes for the Melbourne-Wubbena / code-phase checks [m] and the
  // loss-of-lock indicators. Returns the ArcBreak bits (0 = continues).
  std::uint8_t update(double t_s, double l1_m, double l2_m, double p1_m, double p2_m, std::uint8_t lli1,
                      std::uint8_t lli2, const ArcOptions& options);
  // Epochs in the current arc, this one included (0 when there is no phase).
  int length() const { return length_; }
  // Shifts the stored phases by `delta_m` (a receiver clock jump seen in the
  // code but not the phase, or the reverse), keeping the arc alive.
  void shiftPhase(double delta_m);
  void reset() { *this = SatelliteArc{}; }

 private:
  int length_ = 0;
  double last_t_ = 0.0;
  double gf_[2] = {NAN, NAN};  // geometry-free at the previous two epochs [m]
  double mw_mean_ = 0.0, mw_m2_ = 0.0;  // running mean and sum of squares of MW [cycles]
  int mw_n_ = 0;
  double cmp_ = NAN;   // single-frequency code minus phase at the previous epoch [m]
};

// The Hatch filter of one satellite (window N epochs).
class HatchFilter {
 public:
  // Starts a new arc with this code/phase pair (both metres).
  void restart(double code_m, double phase_m);
  // Continues the arc; returns the smoothed code [m].
  double update(double code_m, double phase_m, int window);
  double value() const { return s_; }
  double lastPhase() const { return last_phase_; }  // phase of the last update [m]
  int count() const { return n_; }
  bool active() const { return n_ > 0; }
  void shiftPhase(double delta_m) { last_phase_ += delta_m; }
  void reset() { *this = HatchFilter{}; }

 private:
  double s_ = 0.0;
  double last_phase_ = 0.0;
  int n_ = 0;
};

}  // namespace ogns
