// The rule `auto` draws by (core/accuracy_bar.h): the representation whose bake report measures
// better. The real corpus meshes are checked against it in tests/gpu/test_real_meshes.cpp.
#include <gtest/gtest.h>

#include "core/accuracy_bar.h"

namespace boxcast {
namespace {

RepresentationReport measured(const char* name, double iou, double holes, double depth = 1e-4) {
  RepresentationReport r;
  r.representation = name;
  r.view_count = 14;
  r.silhouette_iou = iou;
  r.hole_fraction = holes;
  r.median_depth_error = depth;
  return r;
}

TEST(AccuracyBar, HoldsIouHolesAndDepthEachAtItsBound) {
  EXPECT_TRUE(meetsAccuracyBar(measured("planar", kIouBar, kHoleBar, kDepthErrorBar)));
  EXPECT_FALSE(meetsAccuracyBar(measured("planar", kIouBar - 1e-4, 0.0)));
  EXPECT_FALSE(meetsAccuracyBar(measured("planar", 0.99, kHoleBar + 1e-4)));
  EXPECT_FALSE(meetsAccuracyBar(measured("planar", 0.99, 0.0, kDepthErrorBar + 1e-4)));
  EXPECT_TRUE(meetsAccuracyBar(RepresentationReport{"cube"})) << "an unchecked report is not held to it";
}

TEST(AutomaticRepresentation, DrawsTheOneThatMeetsTheBarWhereTheOtherDoesNot) {
  // homer: the cube map is 1.3 % short in holes; planar meets the bar.
  EXPECT_EQ(automaticRepresentation({measured("planar", 0.9919, 1e-4), measured("cube", 0.9702, 0.0131)}, true, true),
            "planar");
  // A cube map that meets the bar beats a planar pack with a higher IoU that does not (holes).
  EXPECT_EQ(automaticRepresentation({measured("planar", 0.985, 0.02), measured("cube", 0.975, 0.005)}, true, true),
            "cube");
}

TEST(AutomaticRepresentation, DrawsTheHigherWorstViewIouWhereBothMeetTheBar) {
  // knot1: planar 0.9705, cube 0.9945.
  EXPECT_EQ(automaticRepresentation({measured("planar", 0.9705, 0.0), measured("cube", 0.9945, 2e-4)}, true, true),
            "cube");
  EXPECT_EQ(automaticRepresentation({measured("cube", 0.9747, 0.0033), measured("planar", 0.9865, 1e-4)}, true, true),
            "planar");
  // Alike in IoU: holes decide, and alike in both, planar.
  EXPECT_EQ(automaticRepresentation({measured("planar", 0.980, 0.008), measured("cube", 0.9805, 0.002)}, true, true),
            "cube");
  EXPECT_EQ(automaticRepresentation({measured("planar", 0.980, 0.002), measured("cube", 0.9805, 0.0025)}, true, true),
            "planar");
}

TEST(AutomaticRepresentation, DrawsPlanarWithoutBothReportsAndTheOnlyOneBaked) {
  EXPECT_EQ(automaticRepresentation({}, true, true), "planar");
  EXPECT_EQ(automaticRepresentation({measured("cube", 0.999, 0.0)}, true, true), "planar");
  EXPECT_EQ(automaticRepresentation({measured("planar", 0.5, 0.5), measured("cube", 0.999, 0.0)}, true, false),
            "planar");
  EXPECT_EQ(automaticRepresentation({measured("planar", 0.999, 0.0), measured("cube", 0.5, 0.5)}, false, true),
            "cube");
}

}  // namespace
}  // namespace boxcast
