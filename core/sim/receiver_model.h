#pragma once
// The simulated GPS receiver of a LEO satellite: what it measures and with
// which errors. Every parameter has a unit and a source; defaults describe a
// CubeSat-class L1 C/A receiver with a zenith-pointing patch antenna.
//
// Measurement model (metres; RINEX 3.05 Sec. 3 for the sign conventions):
//   C1C = rho + c (b - dt_sv,L1) + I1 + e_sis + m1 + n1
//   C2W = rho + c (b - dt_sv,L2) + g I1 + e_sis + m2 + n2          (dual frequency)
//   L1C = [rho + c (b - dt_sv,IF) - I1 + e_sis + lambda1 N1 + p1] / lambda1   [cycles]
//   L2W = [rho + c (b - dt_sv,IF) - g I1 + e_sis + lambda2 N2 + p2] / lambda2
//   D1C = -d/dt [rho + c (b - dt_sv)] / lambda1 + d1                 [Hz]
// rho: geometric range from the satellite at transmission time (light time
// iterated, Earth rotation during the flight: the inverse of thesis
// Algorithm 3.1), b: receiver clock offset, dt_sv,s: the broadcast clock for
// signal s (polynomial + relativistic term - k T_GD, core/gnss/
// ephemeris_source.h), g = (77/60)^2, I1: LEO ionosphere (leo_ionosphere.h),
// e_sis: signal-in-space (broadcast orbit and clock) error, m: multipath,
// n, p, d: thermal noise of the code, carrier and Doppler tracking loops, N:
// integer ambiguities (a new one per tracking arc). Not modelled (all below
// 2 cm for a LEO): Shapiro delay, phase wind-up, antenna phase-centre
// variations, inter-frequency phase biases, higher-order ionosphere; the
// troposphere does not reach a LEO.

#include <cstdint>
#include <string>
#include <vector>

#include "core/gnss/nav_header.h"
#include "core/time/instant.h"

namespace ogns::sim {

// Receiver oscillator: the two-state clock model of thesis Sec. 3.4.3 (bias
// b and drift f, white frequency noise S_b and random-walk frequency noise
// S_f) with the exact discrete covariance over dt
//   Q = [S_b dt + S_f dt^3/3, S_f dt^2/2; S_f dt^2/2, S_f dt]
// and S_b = h_0 / 2, S_f = 2 pi^2 h_-2 from the Allan-variance coefficients
// (Brown & Hwang, Introduction to Random Signals and Applied Kalman
// Filtering, 4th ed. 2012, Sec. 9.3 and its table of timing standards; the
// flicker term h_-1 is not part of the two-state model).
enum class ClockSteering : std::uint8_t {
  kFreeRunning,       // the bias drifts freely (time tags drift away from GPS time)
  kMillisecondJumps,  // the receiver steps its clock by whole milliseconds to keep |b| <= 0.5 ms
};
const char* clockSteeringName(ClockSteering s);  // "free", "ms-jumps"

struct ReceiverClockModel {
  std::string name;                // "TCXO", "OCXO"
  double h0 = 0.0;                 // white frequency noise coefficient [s]
  double h_minus2 = 0.0;           // random-walk frequency coefficient [1/s]
  double initial_bias_max_s = 0.0; // initial bias drawn uniformly in +/- this [s]
  double initial_drift_sigma = 0.0;  // initial fractional frequency offset, N(0, sigma) [s/s]
  ClockSteering steering = ClockSteering::kMillisecondJumps;
  std::string source;

  double sb() const;  // S_b = h0 / 2 [s^2/s]
  double sf() const;  // S_f = 2 pi^2 h_-2 [s^2/s^3]
};
// Temperature-compensated crystal: h0 = 2e-19 s, h-2 = 2e-20 1/s (Brown &
// Hwang 2012; the RDEKF's default clock model); initial offset up to 0.5 ms
// and 1e-7 (0.1 ppm, a calibrated TCXO after warm-up).
ReceiverClockModel tcxoClock();
// Oven-controlled crystal: h0 = 8e-20 s, h-2 = 4e-23 1/s (same table);
// initial offset up to 0.5 ms and 1e-9.
ReceiverClockModel ocxoClock();

// Carrier-to-noise density and the tracking-loop noise it implies.
struct SignalModel {
  // C/N0 of L1 C/A at the antenna boresight (zenith) for a GPS satellite at
  // reference range, and the antenna gain fall-off to the antenna horizon:
  //   C/N0(E, R) = cn0_zenith + (cn0_horizon - cn0_zenith) (1 - sin E) - 20 log10(R / ref_range)
  // (a hemispherical patch: ~ -12 dB from boresight to the horizon; space-
  // borne C/A receivers report 40-50 dB-Hz at high elevation).
  double cn0_zenith_dbhz = 47.0;
  double cn0_horizon_dbhz = 35.0;
  double ref_range_m = 20'200e3;
  // Delay lock loop, noncoherent early-minus-late power discriminator,
  // thermal noise (Kaplan & Hegarty, Understanding GPS, 2nd ed. 2006, ch. 5,
  // DLL thermal noise): sigma = chip sqrt(B_L / (2 C/N0) D (1 + 2 / (T (2 - D) C/N0))).
  double dll_bandwidth_hz = 0.5;   // carrier-aided DLL [Hz]
  double correlator_spacing_chips = 0.5;
  double predetection_s = 0.02;    // coherent integration T [s]
  // Phase lock loop thermal noise (Kaplan & Hegarty 2006, ch. 5):
  // sigma = lambda / (2 pi) sqrt(B_n / C/N0 (1 + 1 / (2 T C/N0))).
  double pll_bandwidth_hz = 15.0;
  // Frequency (Doppler) noise of the carrier loop, white [Hz] at 45 dB-Hz,
  // scaled by 10^((45 - C/N0) / 20).
  double doppler_sigma_hz_45 = 0.05;
  // L2 P(Y) semi-codeless (Z-tracking): effective C/N0 below L1 C/A by the
  // 3 dB of lower received power (IS-GPS-200N Table 3-Va: -161.5 vs -158.5
  // dBW) plus the semi-codeless processing loss (an assumption: such
  // receivers report S2 10-15 dB below S1), with the P-code chip (29.3 m).
  double l2_cn0_loss_db = 14.0;
  // Below this C/N0 the receiver does not track [dB-Hz].
  double tracking_threshold_dbhz = 28.0;
};

// Multipath on the spacecraft body: a first-order Gauss-Markov error per
// satellite and frequency, standard deviation sigma(E) = zenith-to-horizon
// exponential sigma0 exp(-E / E0) in the antenna frame, correlation time tau.
// Carrier multipath (< lambda / 4) is not modelled.
struct MultipathModel {
  double sigma0_m = 1.0;        // at the antenna horizon [m]
  double e0_rad = 0.2617993878; // 15 deg
  double tau_s = 120.0;
};

// Broadcast orbit + clock error as the user sees it (signal-in-space range
// error): per satellite a Gauss-Markov process. GPS SPS PS 2020 Sec. 3.4:
// constellation SIS URE <= 7.8 m (95 %) specified; the measured global
// average is ~0.6 m RMS (Montenbruck, Steigenberger & Hauschild 2018,
// "Multi-GNSS signal-in-space range error assessment", Adv. Space Res. 61).
struct SignalInSpaceModel {
  double sigma_m = 0.6;
  double tau_s = 3600.0;
};

// Topside ionosphere of a LEO receiver (leo_ionosphere.h).
struct IonosphereModel {
  bool enabled = true;
  // Klobuchar coefficients for the full-column vertical delay at the pierce
  // point; default: the broadcast set of 2004-01-01 that RTKLIB uses when a
  // file has none (rtkcmn.c ion_default), moderate solar activity.
  KlobucharCoefficients klobuchar{{0.1118e-07, -0.7451e-08, -0.5961e-07, 0.1192e-06},
                                  {0.1167e+06, -0.2294e+06, -0.1311e+06, 0.1049e+07}};
  double hmf2_m = 350e3;           // F2 peak height of the alpha-Chapman layer [m]
  double scale_height_m = 100e3;   // its scale height (topside + plasmasphere) [m]
};

// One interval during which the receiver is powered.
struct OnWindow {
  Instant on;   // switched on (GPS time)
  Instant off;  // switched off
};

struct ReceiverModel {
  std::string name = "OGNS-SIM L1";        // REC # / TYPE / VERS
  bool dual_frequency = false;              // also C2W L2W S2W
  bool doppler = true;                      // D1C
  int channels = 12;                        // satellites tracked at once
  double interval_s = 10.0;                 // observation interval (receiver time) [s]
  double elevation_mask_rad = 0.1745329252; // 10 deg above the antenna horizon (zenith-pointing antenna)
  double earth_clearance_m = 100e3;         // line of sight must pass this far above the Earth's surface [m]
  double antenna_offset_up_m = 0.0;         // antenna phase centre above the centre of mass, radial [m]
  // Time to first fix after each switch-on (thesis Sec. 2.3.2 / 3.5: 3 min
  // warm start): no observations during it.
  double ttff_s = 180.0;
  // Powered intervals; empty = on for the whole span and tracking from the
  // start (switched on before it).
  std::vector<OnWindow> on_windows;
  ReceiverClockModel clock = tcxoClock();
  SignalModel signal;
  MultipathModel multipath;
  SignalInSpaceModel signal_in_space;
  IonosphereModel ionosphere;
  double code_noise_scale = 1.0;            // multiplies the DLL noise (0 = noiseless code)
  double phase_noise_scale = 1.0;           // multiplies the PLL noise
  double cycle_slip_probability = 0.0;      // per satellite and epoch (0 = no slips)
};

}  // namespace ogns::sim
