#pragma once
// Activation of the IMU control mode by an sEMG co-contraction (docs/design.md "Activation"): both
// channels rise above a threshold within a short window of each other. A refractory time keeps
// one contraction from counting twice; the channels must relax below the threshold before the
// next one counts.

#include <cmath>

namespace forearm {

struct CoContractionSettings {
  double threshold_v = 0.4;
  double window_s = 0.25;  // the two rises must come this close together
  double refractory_s = 1.0;
};

struct CoContractionState {
  double rise_s[2] = {NAN, NAN};
  double last_event_s = -INFINITY;
  bool armed = true;  // false until both channels relaxed after an event
};

// True when this sample completes a co-contraction.
bool cocontraction_step(const CoContractionSettings& settings, CoContractionState& state,
                        double t_s, double u1_v, double u2_v);

}  // namespace forearm
