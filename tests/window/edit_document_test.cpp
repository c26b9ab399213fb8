// The document of `btftile edit` (apps/btftile/edit_document.h): whole-
// snapshot undo/redo of unlimited depth, redo cleared by a new commit,
// no-op commits ignored, removal of a feature renumbering its placements.
// Pure data: no window, no synthesis.
#include "apps/btftile/edit_document.h"
#include "engine/util/error.h"

#include <gtest/gtest.h>

namespace btf::app {
namespace {

engine::FeatureMask square(const std::string& name, int x, int y) {
  engine::FeatureMask f;
  f.name = name;
  f.x = x;
  f.y = y;
  f.width = f.height = 2;
  f.mask.assign(4, 1);
  return f;
}

engine::FeaturePlacement edge(int feature, int colour, int x) {
  engine::FeaturePlacement p;
  p.feature = feature;
  p.colour = colour;
  p.x = x;
  p.y = 7;
  return p;
}

TEST(EditDocument, UndoRedoWalkThroughEverySnapshot) {
  EditDocument doc;
  std::vector<EditSnapshot> states{doc.current()};
  ASSERT_TRUE(doc.commit(withFeature(doc.current(), square("a", 1, 1)), "segment a"));
  states.push_back(doc.current());
  for (int i = 0; i < 50; ++i) {  // deep history
    ASSERT_TRUE(doc.commit(withPlacement(doc.current(), edge(0, i % 2, 8 + i % 5)), "place"));
    states.push_back(doc.current());
  }
  EXPECT_EQ(doc.undoDepth(), 51u);
  for (std::size_t i = states.size() - 1; i > 0; --i) {
    EXPECT_EQ(doc.current(), states[i]);
    ASSERT_TRUE(doc.undo());
  }
  EXPECT_EQ(doc.current(), states[0]);
  EXPECT_FALSE(doc.undo());
  EXPECT_EQ(doc.redoDepth(), 51u);
  EXPECT_EQ(doc.redoLabel(), "segment a");
  for (std::size_t i = 1; i < states.size(); ++i) {
    ASSERT_TRUE(doc.redo());
    EXPECT_EQ(doc.current(), states[i]);
  }
  EXPECT_FALSE(doc.redo());
}

TEST(EditDocument, CommitClearsRedoAndIgnoresNoOps) {
  EditDocument doc;
  doc.commit(withFeature(doc.current(), square("a", 1, 1)), "segment a");
  doc.commit(withPlacement(doc.current(), edge(0, 0, 9)), "place 1");
  doc.undo();
  EXPECT_EQ(doc.redoDepth(), 1u);
  EXPECT_FALSE(doc.commit(doc.current(), "nothing"));
  EXPECT_EQ(doc.redoDepth(), 1u);  // a no-op keeps the redo stack
  doc.commit(withPlacement(doc.current(), edge(0, 1, 10)), "place 2");
  EXPECT_EQ(doc.redoDepth(), 0u);
  EXPECT_EQ(doc.undoLabel(), "place 2");
  EXPECT_TRUE(doc.modified());
  doc.markSaved();
  EXPECT_FALSE(doc.modified());
  doc.undo();
  EXPECT_TRUE(doc.modified());
}

TEST(EditDocument, RemovingAFeatureRenumbersPlacements) {
  EditSnapshot s;
  s = withFeature(s, square("a", 1, 1));
  s = withFeature(s, square("b", 5, 5));
  s = withFeature(s, square("c", 9, 9));
  s = withPlacement(s, edge(0, 0, 8));
  s = withPlacement(s, edge(1, 1, 8));
  s = withPlacement(s, edge(2, 0, 12));
  const EditSnapshot r = withoutFeature(s, 1);
  ASSERT_EQ(r.constraints.features.size(), 2u);
  EXPECT_EQ(r.constraints.features[1].name, "c");
  ASSERT_EQ(r.constraints.placements.size(), 2u);
  EXPECT_EQ(r.constraints.placements[0], edge(0, 0, 8));
  EXPECT_EQ(r.constraints.placements[1], edge(1, 0, 12));  // c is feature 1 now
  EXPECT_THROW(withoutFeature(s, 3), Error);
  EXPECT_THROW(withPlacement(s, edge(3, 0, 8)), Error);
}

TEST(EditDocument, FreshNamesAndLookup) {
  EditDocument doc;
  EXPECT_EQ(doc.freshFeatureName("hole"), "hole");
  doc.commit(withFeature(doc.current(), square("hole", 1, 1)), "segment");
  doc.commit(withFeature(doc.current(), square("hole2", 4, 4)), "segment");
  EXPECT_EQ(doc.freshFeatureName("hole"), "hole3");
  EXPECT_EQ(doc.findFeature("hole2"), 1);
  EXPECT_EQ(doc.findFeature("nope"), -1);
  EXPECT_EQ(describePlacement(doc.constraints(), edge(1, 1, 9)), "feature hole2 on edge colour 1 at (9, 7)");
}

}  // namespace
}  // namespace btf::app
