// OwnClock: the clock of an effect that steps at its own rate (heat, steam), not the fluid's. At the
// start of each fluid step it says whether the effect's interval has passed since its last own step, and
// by how much time to step; the first call only starts it.
#pragma once

#include <algorithm>

namespace sph {

class OwnClock {
 public:
  /// At time t: true when inInterval (less a rounding margin) has passed since the last own step, with
  /// the time since then in outElapsed; that step is then taken, so the clock restarts at t.
  bool due(double inTime, double inInterval, double& outElapsed) {
    if (m_last < 0.0) {
      m_last = inTime;
      return false;
    }
    outElapsed = inTime - m_last;
    if (outElapsed < inInterval * (1.0 - 1e-6)) return false;
    m_last = inTime;
    // An effect switched off for a while (World::setEffectOn) does not make up for that time in one step,
    // which its explicit stability was not checked for: at most two intervals.
    outElapsed = std::min(outElapsed, 2.0 * inInterval);
    return true;
  }
  /// The time of the last own step (-1: none yet), for checkpoints.
  double last() const { return m_last; }
  void setLast(double inLast) { m_last = inLast; }

 private:
  double m_last = -1.0;
};

}  // namespace sph
