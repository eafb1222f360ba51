#include <gtest/gtest.h>

#include "analysis/statechart.h"
#include "pipeline/check.h"

namespace lr {
namespace {

TEST(Statechart, ScrewingSkillBecomesOneCompositeState) {
  auto run = RunCheck(CheckOptionsFor({LR_SOURCE_DIR "/models"}));
  const ModelSymbol* model = run->symbols->FindModel("assembly.screwing.Screwing");
  ASSERT_NE(model, nullptr);
  const Statechart chart = BuildStatechart(*run->program, *model);
  ASSERT_EQ(chart.states.size(), 7u);  // root, four actions, two finals
  const StatechartState& root = chart.states[0];
  EXPECT_EQ(root.kind, StatechartState::Kind::kComposite);
  EXPECT_EQ(root.children.size(), 6u);
  ASSERT_GE(root.initial, 0);
  EXPECT_EQ(chart.states[root.initial].name, "spin");
  // The start transition binds too: `start -> spin (maxTorque = torque)`.
  bool start_binds_torque = false;
  for (const StatechartBinding& b : root.initial_bindings) {
    if (b.parameter == "maxTorque") {
      start_binds_torque = b.source == StatechartBinding::Source::kAssigned && b.text == "torque";
    }
  }
  EXPECT_TRUE(start_binds_torque);
  EXPECT_EQ(chart.transitions.size(), 8u);  // `spin:pushed, spin:pulled` counts twice
  bool saw_binding = false;
  for (const StatechartTransition& t : chart.transitions) {
    if (chart.states[t.source].name == "regrasp" && t.outcome == "closed") {
      for (const StatechartBinding& b : t.bindings) {
        if (b.parameter == "maxTorque") {
          EXPECT_EQ(b.source, StatechartBinding::Source::kAssigned);
          EXPECT_EQ(b.text, "torque");
          saw_binding = true;
        }
        if (b.parameter == "gripper") {
          EXPECT_EQ(b.source, StatechartBinding::Source::kRuntime);
        }
      }
    }
  }
  EXPECT_TRUE(saw_binding);
}

TEST(Statechart, ProcessExpandsEveryLayer) {
  auto run = RunCheck(CheckOptionsFor({LR_SOURCE_DIR "/models"}));
  const ModelSymbol* model = run->symbols->FindModel("nxt.cleanup.CollectBlueObjects");
  ASSERT_NE(model, nullptr);
  const Statechart chart = BuildStatechart(*run->program, *model);
  int simple = 0, max_depth = 0;
  for (const StatechartState& s : chart.states) {
    int depth = 0;
    for (int p = s.parent; p >= 0; p = chart.states[p].parent) ++depth;
    max_depth = std::max(max_depth, depth);
    if (s.kind == StatechartState::Kind::kSimple) {
      ++simple;
      EXPECT_EQ(s.model->kind, ast::ModelKind::kAction);
    }
  }
  EXPECT_EQ(max_depth, 3);  // process > task > skill > action
  EXPECT_GE(simple, 14);
}

}  // namespace
}  // namespace lr
