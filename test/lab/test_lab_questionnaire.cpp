// forearm-lab and the questionnaire: the viz of a protocol's block asks it on the operator panel
// (--questionnaire, --questionnaire-out <session>/questionnaire.jsonl, --block) only for a real
// participant with the panel shown, and the shipped instrument's parts follow the two-DoF
// protocol's block names (thesis §6.3.1: after each experiment except the mouse).

#include "lab/block_plan.hpp"
#include "lab/protocol.hpp"
#include "lab/session_bus.hpp"
#include "questionnaire/questionnaire.hpp"
#include "bus/task_commands.hpp"

#include <gtest/gtest.h>

namespace forearm::lab {
namespace {

using Args = std::vector<std::string>;

TEST(LabQuestionnaire, TheVizAsksItOfARealParticipantWithThePanel) {
  LabSettings s;
  s.protocol = load_protocol("two-dof");
  s.participant_id = "P01";
  s.group = "able-bodied";
  const std::vector<BlockPlan> plans = plan_blocks(s);
  ASSERT_EQ(plans.size(), 6u);
  EXPECT_EQ(questionnaire_viz_arguments(s, "/s", plans[0], false),
            (Args{"--questionnaire", "thesis_appendix_a", "--questionnaire-out",
                  "/s/questionnaire.jsonl", "--block", "cursor-emg4"}));
  EXPECT_TRUE(questionnaire_viz_arguments(s, "/s", plans[0], true).empty()) << "no panel";
  LabSettings simulated = s;
  simulated.simulated_participant = true;
  EXPECT_TRUE(questionnaire_viz_arguments(simulated, "/s", plans[0], false).empty());
  LabSettings none = s;
  none.questionnaire = "none";
  EXPECT_TRUE(questionnaire_viz_arguments(none, "/s", plans[0], false).empty());
  LabSettings one_task = s;
  one_task.protocol.reset();
  EXPECT_TRUE(questionnaire_viz_arguments(one_task, "/s", plans[0], false).empty());
}

TEST(LabQuestionnaire, TheThesisPartsFollowTheTwoDofProtocolsBlocks) {
  LabSettings s;
  s.protocol = load_protocol("two-dof");
  const Questionnaire q = load_questionnaire("thesis_appendix_a");
  std::vector<std::string> with_parts_after;
  for (const BlockPlan& plan : plan_blocks(s))
    if (!q.parts_after(plan.block.name, "prosthesis-user").empty())
      with_parts_after.push_back(plan.block.name);
  EXPECT_EQ(with_parts_after, (std::vector<std::string>{"cursor-emg4", "prosthesis-emg4",
                                                        "cursor-imu", "prosthesis-imu"}));
  for (const QuestionnairePart& part : q.parts) {
    const std::string block = part.after_block.empty() ? part.before_block : part.after_block;
    bool found = false;
    for (const BlockPlan& plan : plan_blocks(s)) found = found || plan.block.name == block;
    EXPECT_TRUE(found) << part.id << ": no block '" << block << "' in the two-DoF protocol";
  }
}

TEST(LabQuestionnaire, TheLabHearsThePanelsDone) {
  bus::NodeOptions options;
  options.lcm_url = "memq://";
  options.channel_prefix = "Q_";
  SessionBus session(options);
  control_cmd_t m{};
  m.command = bus::kTaskCommand;
  m.argument = bus::kTaskStart;  // another panel command: not the questionnaire's
  session.lcm().publish("Q_CONTROL_CMD", &m);
  session.handle(0);
  EXPECT_FALSE(session.questionnaire_done());
  m.argument = bus::kQuestionnaireDone;
  session.lcm().publish("CONTROL_CMD", &m);  // another rig's
  session.handle(0);
  EXPECT_FALSE(session.questionnaire_done());
  session.lcm().publish("Q_CONTROL_CMD", &m);
  session.handle(0);
  EXPECT_TRUE(session.questionnaire_done());
  session.reset_questionnaire_done();
  EXPECT_FALSE(session.questionnaire_done());
}

}  // namespace
}  // namespace forearm::lab
