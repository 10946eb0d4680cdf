#include "participant_model/participant_population.hpp"

#include "participant_model/participant_random.hpp"

#include <cmath>
#include <stdexcept>

namespace forearm {

namespace {

// A lognormal factor with mean 1 and coefficient of variation cv: σ² = ln(1 + cv²), μ = −σ²/2.
double mean_one_factor(double cv, std::mt19937_64& rng) {
  const double sigma2 = std::log1p(cv * cv);
  return std::exp(-0.5 * sigma2 + std::sqrt(sigma2) * participant_normal(rng));
}

void scale(DeviceMotorSettings& d, double time, double endpoint) {
  d.fitts.a_s *= time;
  d.fitts.b_s_per_bit *= time;
  d.endpoint_sd_along *= endpoint;
  d.endpoint_sd_across *= endpoint;
}

}  // namespace

void validate(const PopulationSpread& s) {
  for (const auto& [name, v] :
       {std::pair<const char*, double>{"reaction_time_cv", s.reaction_time_cv},
        {"movement_time_cv", s.movement_time_cv},
        {"endpoint_cv", s.endpoint_cv}})
    if (!(std::isfinite(v) && v >= 0))
      throw std::invalid_argument(std::string("population spread: ") + name +
                                  " must be finite and >= 0");
}

ParticipantSettings individual_participant(const ParticipantSettings& population,
                                           const PopulationSpread& spread, uint64_t seed) {
  validate(spread);
  std::mt19937_64 rng(participant_seed(seed, 7));
  const double reaction = mean_one_factor(spread.reaction_time_cv, rng);
  const double time = mean_one_factor(spread.movement_time_cv, rng);
  const double endpoint = mean_one_factor(spread.endpoint_cv, rng);
  ParticipantSettings p = population;
  p.reaction_time_mean_s *= reaction;
  p.reaction_time_sd_s *= reaction;
  p.reaction_time_min_s = std::min(p.reaction_time_min_s, p.reaction_time_mean_s);
  for (DeviceMotorSettings* d : {&p.mouse, &p.imu, &p.emg4}) scale(*d, time, endpoint);
  validate(p);
  return p;
}

}  // namespace forearm
