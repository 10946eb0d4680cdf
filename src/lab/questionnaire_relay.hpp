#pragma once
// The session host's lab in a rig whose viz runs on another PC (docs/rig.md): the operator
// panel's questionnaire answers come over the bus (QUESTIONNAIRE_ANSWER, one per line of the
// display's questionnaire.jsonl), and this appends each to the session's questionnaire.jsonl as
// it arrives, byte for byte, so the answers are in the session as they are given. The viz sends
// all its lines again before its Done (a datagram lost on the LAN): a line already written is
// dropped, so every answer is written once. With the viz on this PC the viz is the file's only
// writer and no relay is made.

#include "bus/channels.hpp"

#include "forearm/questionnaire_answer_t.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <set>
#include <string>

namespace forearm::lab {

class QuestionnaireRelay {
 public:
  // Appends to `path` the answers of `participant` heard on `channels`' QUESTIONNAIRE_ANSWER
  // (served by whoever handles `lcm`).
  QuestionnaireRelay(lcm::LCM& lcm, const bus::Channels& channels, std::string path,
                     std::string participant);
  ~QuestionnaireRelay();
  QuestionnaireRelay(const QuestionnaireRelay&) = delete;
  QuestionnaireRelay& operator=(const QuestionnaireRelay&) = delete;

  int64_t appended() const { return appended_; }  // lines written to the file
  int64_t repeats() const { return repeats_; }    // lines heard again and dropped
  int64_t refused() const { return refused_; }    // not an answer line of this participant

 private:
  void on_answer(const lcm::ReceiveBuffer*, const std::string&, const questionnaire_answer_t* m);

  lcm::LCM& lcm_;
  lcm::Subscription* subscription_ = nullptr;
  std::string path_, participant_;
  std::set<std::string> written_;
  int64_t appended_ = 0, repeats_ = 0, refused_ = 0;
};

}  // namespace forearm::lab
