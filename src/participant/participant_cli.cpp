#include "participant/participant_cli.hpp"

#include "bus/cli.hpp"
#include "bus/shutdown.hpp"
#include "common/atomic_file.hpp"
#include "participant_model/participant_file.hpp"
#include "participant_model/participant_study.hpp"
#include "orientation/four_channel_config.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace forearm::participant {

void add_participant_options(CLI::App& app, ParticipantCliOptions& o) {
  bus::add_node_options(app, o.node.bus);
  app.add_option(
         "--device", o.device,
         "mouse | emg4 | imu (then this process is the simulated IMU, in place of forearm-acquire)")
      ->capture_default_str()
      ->check(CLI::IsMember({"mouse", "emg4", "imu"}));
  app.add_option("--gain", o.node.gain,
                 "imu: the control law's k (forearm-track --gain) the person is used to")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--imu-preset", o.node.imu_preset,
                 "imu: the simulated sensor: ideal | bmx055 | thesis")
      ->capture_default_str()
      ->check(CLI::IsMember({"ideal", "bmx055", "thesis"}));
  app.add_option("--participant-file", o.person_file,
                 "the person's parameters (JSON with units and sources)");
  app.add_option("--emg-config", o.emg_config,
                 "the four-channel parameters the tracker uses (forearm-track --emg-config)");
  app.add_option("--group", o.group,
                 "the participant group of §5.5.1: able-bodied (novices of both controls, the "
                 "mouse in the dominant "
                 "hand) | prosthesis-user (prior four-channel practice, the mouse in the healthy "
                 "left hand); the "
                 "differences and their sources are the file's \"groups\"")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& value) {
            try {
              parse_participant_group(value);
              return std::string();
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
          },
          "able-bodied|prosthesis-user", "participant group"));
  app.add_option("--day", o.node.day, "training day, for the learning law (1 = first session)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--seed", o.node.seed, "seed: the same seed is the same person doing the same")
      ->capture_default_str();
  app.add_flag("--population-mean", o.population_mean,
               "be the population's mean person instead of the individual the seed draws "
               "(participant_model/participant_population.hpp: between-person spread of speed and "
               "precision)");
  app.add_option("--rate-hz", o.node.rate_hz,
                 "model steps per second (mouse set-points / EMG samples)")
      ->capture_default_str()
      ->check(CLI::Range(20.0, 2000.0));
  app.add_option("--duration-s", o.node.duration_s,
                 "stop after this long (default: when the task runner says done)")
      ->check(CLI::PositiveNumber);
  app.add_option(
      "--group-study", o.group_study,
      "write the in-process study (participant_model/participant_study.hpp: the thesis' design, 12 "
      "able-bodied and 5 prosthesis users, the population of --participant-file) to "
      "this CSV, one row per task, device and group, and exit without the bus");
}

ParticipantNodeSettings participant_node_settings(const ParticipantCliOptions& o) {
  ParticipantNodeSettings s = o.node;
  s.device = parse_tac_device(o.device);
  if (!o.person_file.empty()) s.person = load_participant_settings(o.person_file);
  s.person.group = parse_participant_group(o.group);  // before the draw: the individual keeps it
  if (!o.emg_config.empty()) s.four_channel = load_four_channel_config(o.emg_config);
  if (!o.population_mean) s.person = individual_participant(s.person, PopulationSpread{}, s.seed);
  return s;
}

void write_group_study(const ParticipantCliOptions& o, const std::string& path) {
  const ParticipantSettings population =
      o.person_file.empty() ? ParticipantSettings{} : load_participant_settings(o.person_file);
  const std::string csv =
      group_study_csv(simulate_group_study(population, StudyPlantSettings{}, GroupStudyDesign{}));
  write_file_atomically(path, csv);
}

int run_participant(const ParticipantCliOptions& o) {
  if (!o.group_study.empty()) {
    write_group_study(o, o.group_study);
    std::printf("forearm-participant: in-process group study written to %s\n",
                o.group_study.c_str());
    return 0;
  }
  const ParticipantNodeSettings s = participant_node_settings(o);
  bus::install_shutdown_handler();
  const ParticipantNodeReport r = run_participant_node(s);
  std::printf("forearm-participant: %d targets seen, %lld steps, %lld messages published\n",
              r.targets_seen, (long long)r.steps, (long long)r.published);
  return 0;
}

}  // namespace forearm::participant
