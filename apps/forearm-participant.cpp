// forearm-participant: the simulated participant on the bus (issue 8), for sessions without
// anyone present: in CI, in the demo, and to pilot a protocol before recruiting.

#include "bus/cli.hpp"
#include "bus/shutdown.hpp"
#include "study/participant_file.hpp"
#include "study/participant_population.hpp"
#include "study/participant_study.hpp"
#include "participant/participant_node.hpp"
#include "tracker/control_config.hpp"

#include <cstdio>
#include <fstream>

using namespace forearm;

int main(int argc, char** argv) {
  CLI::App app{
      "forearm-participant: a simulated person doing the TAC tasks (reaction time, minimum-jerk "
      "submovements with Fitts' law durations and signal-dependent noise, corrections, the "
      "four-channel control's joint-by-joint strategy, learning over days). It watches "
      "TASK_STATE and the set-points like a person at the screen and acts through the device: "
      "the mouse (SETPOINT), the two sEMG electrodes (EMG, for forearm-track --scheme emg4), or "
      "the forearm with the IMU on it (IMU, for forearm-track's orientation control).",
      "forearm-participant"};
  app.footer(
      "Examples:\n"
      "  forearm-participant --device mouse &  forearm-task --task cursor --device mouse "
      "--autostart\n"
      "  forearm-participant --device imu --rate-hz 100 &  forearm-track &  forearm-task --device "
      "imu --autostart\n"
      "  forearm-participant --device emg4 --day 3 --seed 7 --participant-file "
      "data/participant/default.json\n"
      "      (seed 7 is one person of the population the file describes; --population-mean for its "
      "mean)\n"
      "  forearm-participant --device emg4 --group prosthesis-user   (prior four-channel practice; "
      "the mouse in the left hand)\n"
      "  forearm-lab --task cursor --device mouse --simulated-participant   (the lab starts it)\n"
      "  forearm-participant --group-study in-process.csv   (no bus: the in-process study of the "
      "thesis' design per group, for forearm-report --in-process)\n"
      "Parameters and their sources: data/participant/default.json (the compiled-in defaults).\n");
  participant::ParticipantNodeSettings s;
  bus::add_node_options(app, s.bus);
  std::string device = "mouse", person_file, emg_config;
  app.add_option(
         "--device", device,
         "mouse | emg4 | imu (then this process is the simulated IMU, in place of forearm-acquire)")
      ->capture_default_str()
      ->check(CLI::IsMember({"mouse", "emg4", "imu"}));
  app.add_option("--gain", s.gain,
                 "imu: the control law's k (forearm-track --gain) the person is used to")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--imu-preset", s.imu_preset, "imu: the simulated sensor: ideal | bmx055 | thesis")
      ->capture_default_str()
      ->check(CLI::IsMember({"ideal", "bmx055", "thesis"}));
  app.add_option("--participant-file", person_file,
                 "the person's parameters (JSON with units and sources)");
  app.add_option("--emg-config", emg_config,
                 "the four-channel parameters the tracker uses (forearm-track --emg-config)");
  std::string group = to_string(ParticipantGroup::kAbleBodied);
  app.add_option("--group", group,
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
  app.add_option("--day", s.day, "training day, for the learning law (1 = first session)")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1000.0));
  app.add_option("--seed", s.seed, "seed: the same seed is the same person doing the same")
      ->capture_default_str();
  bool population_mean = false;
  app.add_flag("--population-mean", population_mean,
               "be the population's mean person instead of the individual the seed draws "
               "(study/participant_population.hpp: between-person spread of speed and precision)");
  app.add_option("--rate-hz", s.rate_hz, "model steps per second (mouse set-points / EMG samples)")
      ->capture_default_str()
      ->check(CLI::Range(20.0, 2000.0));
  app.add_option("--duration-s", s.duration_s,
                 "stop after this long (default: when the task runner says done)")
      ->check(CLI::PositiveNumber);

  std::string group_study;
  app.add_option("--group-study", group_study,
                 "write the in-process study (study/participant_study.hpp: the thesis' design, 12 "
                 "able-bodied and 5 prosthesis users, the population of --participant-file) to "
                 "this CSV, one row per task, device and group, and exit without the bus");

  return bus::run_main(app, argc, argv, [&] {
    if (!group_study.empty()) {
      const ParticipantSettings population =
          person_file.empty() ? ParticipantSettings{} : load_participant_settings(person_file);
      const std::string csv = group_study_csv(
          simulate_group_study(population, StudyPlantSettings{}, GroupStudyDesign{}));
      std::ofstream out(group_study);
      out << csv;
      out.close();
      if (!out) throw std::runtime_error("cannot write '" + group_study + "'");
      std::printf("forearm-participant: in-process group study written to %s\n",
                  group_study.c_str());
      return 0;
    }
    s.device = parse_tac_device(device);
    if (!person_file.empty()) s.person = load_participant_settings(person_file);
    s.person.group =
        parse_participant_group(group);  // before the draw: the individual keeps the group
    if (!emg_config.empty()) s.four_channel = load_four_channel_config(emg_config);
    if (!population_mean) s.person = individual_participant(s.person, PopulationSpread{}, s.seed);
    bus::install_shutdown_handler();
    const participant::ParticipantNodeReport r = participant::run_participant_node(s);
    std::printf("forearm-participant: %d targets seen, %lld steps, %lld messages published\n",
                r.targets_seen, (long long)r.steps, (long long)r.published);
    return 0;
  });
}
