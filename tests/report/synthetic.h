#pragma once
// Synthetic logs with a known answer, for the KPI tests: a straight stop at constant
// deceleration sampled exactly from the analytic motion.

#include <algorithm>
#include <cmath>
#include <string>

#include "report/log.h"

namespace hilrig::report::synthetic {

struct StopSpec {
  double v0_mps = 27.0;
  double decel_mps2 = 8.0;
  double brake_at_s = 0.5;  ///< the first braked frame starts here (a multiple of dt)
  double dt_s = 0.001;
  double tail_s = 0.2;  ///< frames at rest after the stop
};

/// States after each frame k (sim_time (k + 1) dt): speed v0 until brake_at_s, then
/// v0 - a (t - brake_at_s) down to 0; x the exact integral; wheels rolling without slip; pedal
/// force 400 N in every frame that starts at or after brake_at_s.
inline RunLog ConstantDecelStop(const StopSpec& s) {
  RunLog log;
  log.path = "synthetic/constant_decel.lcm";
  const double t_stop = s.brake_at_s + s.v0_mps / s.decel_mps2;
  const auto frames = static_cast<int>(std::ceil((t_stop + s.tail_s) / s.dt_s));
  for (int k = 0; k < frames; ++k) {
    hilrig::vehicle_state_t m{};
    m.frame = k;
    const double t = (k + 1) * s.dt_s;
    m.sim_time_s = t;
    m.utime = std::llround(t * 1e6);
    const double tb = std::clamp(t - s.brake_at_s, 0.0, t_stop - s.brake_at_s);
    const double v = t < s.brake_at_s ? s.v0_mps : std::max(0.0, s.v0_mps - s.decel_mps2 * tb);
    m.x_m = s.v0_mps * std::min(t, s.brake_at_s) + s.v0_mps * tb - 0.5 * s.decel_mps2 * tb * tb;
    m.speed_mps = m.vx_mps = v;
    m.ax_mps2 = t < s.brake_at_s || v == 0.0 ? 0.0 : -s.decel_mps2;
    // The pedal acts from the frame that starts at brake_at_s.
    const bool braking = k * s.dt_s >= s.brake_at_s - 1e-12;
    m.brake_pedal_force_n = braking ? 400.0 : 0.0;
    for (int w = 0; w < 4; ++w) {
      m.wheel_speed_mps[w] = v;
      m.mu_road[w] = 1.0;
      m.caliper_pressure_bar[w] = braking ? 60.0 : 0.0;
    }
    log.states.push_back(m);
  }
  return log;
}

}  // namespace hilrig::report::synthetic
