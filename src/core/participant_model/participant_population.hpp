#pragma once
// Different people, so that the seeds of a study are not all the same person: one individual drawn
// from the population the default parameters describe. Each of the person's speed and precision
// parameters is multiplied by a lognormal factor with mean 1, so the population mean — what the
// in-silico study is calibrated to (participant_settings.hpp) — is kept, and the spread between
// people is the coefficient of variation given here.
//
// The spreads are assumptions, not measurements: between-participant CVs of 10–25 % for movement
// time and end-point scatter are typical of pointing studies (e.g. MacKenzie 1992's per-subject
// Fitts fits), and of ~10 % for simple reaction time (Luce 1986). The thesis reports per-
// participant means (Fig. 6.13–6.15) with a spread of this order. One factor per person scales
// all devices' Fitts' a and b together ("a quick mover"), one all end-point SDs, so that a
// person fast with the mouse is fast with the IMU too.

#include "participant_model/participant_settings.hpp"

#include <cstdint>

namespace forearm {

struct PopulationSpread {
  double reaction_time_cv = 0.10;
  double movement_time_cv = 0.15;  // Fitts' a and b, every device
  double endpoint_cv = 0.20;       // end-point SDs, every device
};

// Throws std::invalid_argument naming a negative or non-finite CV.
void validate(const PopulationSpread& spread);

// The person with this seed; the same seed gives the same person on every platform.
ParticipantSettings individual_participant(const ParticipantSettings& population,
                                           const PopulationSpread& spread, uint64_t seed);

}  // namespace forearm
