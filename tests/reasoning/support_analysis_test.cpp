// Deterministic support analysis: a labelled table of hand-built scenes with known support
// edges, each checked under several rigid transforms of the whole scene, with both methods.
#include "cairn/reasoning/support_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <sstream>

#include "cairn/core/error.h"
#include "scene_builders.h"

namespace cairn::reasoning {
namespace {

using Eigen::Vector3d;
using testing::addObject;
using testing::makeBox;
using testing::makeCylinder;
using testing::makeSphere;
using testing::tableScene;
using Edges = std::set<std::pair<int, int>>;
constexpr int T = kTableId;

struct SceneCase {
  std::string name;
  std::function<Scene()> build;  // z-up frame, table z = 0
  Edges steq;                    // expected edges of steq
  Edges steq_sp;                 // expected edges of steq-sp
  std::set<int> unsupported;     // expected unsupported objects (both methods)
};

Scene stackOfTwo(double gap) {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.2, 0.2, 0.1}));
  addObject(&s, 3, makeBox({0.02, 0, 0.15 + gap}, {0.1, 0.1, 0.1}));
  return s;
}

std::vector<SceneCase> sceneCases() {
  std::vector<SceneCase> cases;
  cases.push_back({"stack of two boxes",
                   [] { return stackOfTwo(0.0); },
                   {{T, 2}, {2, 3}},
                   {{T, 2}, {2, 3}},
                   {}});
  cases.push_back({"stack of two boxes, slightly penetrating (2 mm)",
                   [] { return stackOfTwo(-0.002); },
                   {{T, 2}, {2, 3}},
                   {{T, 2}, {2, 3}},
                   {}});
  cases.push_back({"stack of two boxes, just apart (delta + 2 mm): top one floats",
                   [] { return stackOfTwo(0.012); },
                   {{T, 2}},
                   {{T, 2}},
                   {3}});
  cases.push_back({"stack of three boxes",
                   [] {
                     Scene s = stackOfTwo(0.0);
                     addObject(&s, 4, makeBox({0.0, 0.01, 0.24}, {0.08, 0.08, 0.08}));
                     return s;
                   },
                   {{T, 2}, {2, 3}, {3, 4}},
                   {{T, 2}, {2, 3}, {3, 4}},
                   {}});
  cases.push_back({"box bridging two boxes",
                   [] {
                     Scene s = tableScene();
                     addObject(&s, 2, makeBox({-0.1, 0, 0.05}, {0.1, 0.1, 0.1}));
                     addObject(&s, 3, makeBox({0.1, 0, 0.05}, {0.1, 0.1, 0.1}));
                     addObject(&s, 4, makeBox({0, 0, 0.12}, {0.35, 0.1, 0.04}));
                     return s;
                   },
                   {{T, 2}, {T, 3}, {2, 4}, {3, 4}},
                   {{T, 2}, {T, 3}, {2, 4}, {3, 4}},
                   {}});
  cases.push_back(
      {"box leaning on a box", testing::leaningBoard, {{T, 2}, {T, 3}, {2, 3}}, {{T, 2}, {T, 3}, {2, 3}}, {}});
  cases.push_back({"cylinder lying on a box",
                   [] {
                     Scene s = tableScene();
                     addObject(&s, 2, makeBox({0, 0, 0.05}, {0.3, 0.3, 0.1}));
                     addObject(&s, 3, makeCylinder({0, 0.02, 0.14}, Vector3d::UnitX(), 0.04, 0.2));
                     return s;
                   },
                   {{T, 2}, {2, 3}},
                   {{T, 2}, {2, 3}},
                   {}});
  cases.push_back({"cylinder standing on a cylinder",
                   [] {
                     Scene s = tableScene();
                     addObject(&s, 2, makeCylinder({0, 0, 0.06}, Vector3d::UnitZ(), 0.05, 0.12));
                     addObject(&s, 3, makeCylinder({0, 0.01, 0.17}, Vector3d::UnitZ(), 0.04, 0.1));
                     return s;
                   },
                   {{T, 2}, {2, 3}},
                   {{T, 2}, {2, 3}},
                   {}});
  cases.push_back({"sphere in the groove between two boxes",
                   [] {
                     Scene s = tableScene();
                     addObject(&s, 2, makeBox({-0.06, 0, 0.05}, {0.1, 0.1, 0.1}));
                     addObject(&s, 3, makeBox({0.06, 0, 0.05}, {0.1, 0.1, 0.1}));
                     const double r = 0.05;
                     addObject(&s, 4, makeSphere({0, 0, 0.1 + std::sqrt(r * r - 0.01 * 0.01)}, r));
                     return s;
                   },
                   {{T, 2}, {T, 3}, {2, 4}, {3, 4}},
                   {{T, 2}, {T, 3}, {2, 4}, {3, 4}},
                   {}});
  cases.push_back({"top-down: overhanging board held by a box on its supported end",
                   [] {
                     Scene s = tableScene();
                     addObject(&s, 2, makeBox({0.075, 0, 0.05}, {0.15, 0.1, 0.1}));
                     addObject(&s, 3, makeBox({0.2, 0, 0.11}, {0.4, 0.1, 0.02}));
                     addObject(&s, 4, makeBox({0.05, 0, 0.17}, {0.1, 0.1, 0.1}));
                     return s;
                   },
                   {{T, 2}, {2, 3}, {3, 4}, {4, 3}},
                   {{T, 2}, {2, 3}, {3, 4}, {4, 3}},
                   {}});
  cases.push_back({"two boxes side by side (no support between them)",
                   [] {
                     Scene s = tableScene();
                     addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
                     addObject(&s, 3, makeBox({0.1, 0.02, 0.06}, {0.1, 0.1, 0.12}));
                     return s;
                   },
                   {{T, 2}, {T, 3}},
                   {{T, 2}, {T, 3}},
                   {}});
  cases.push_back({"floating object reported unsupported",
                   [] {
                     Scene s = tableScene();
                     addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
                     addObject(&s, 3, makeSphere({0.4, 0, 0.3}, 0.05));
                     return s;
                   },
                   {{T, 2}},
                   {{T, 2}},
                   {3}});
  return cases;
}

Edges edgesOf(const SupportRelation& r) {
  Edges e;
  for (const auto& x : r.edges) e.insert({x.supporter, x.supported});
  return e;
}

std::string str(const Edges& e) {
  std::ostringstream o;
  for (const auto& [a, b] : e) o << "(" << a << "," << b << ") ";
  return o.str();
}

TEST(SupportAnalysis, LabelledScenesUnderRigidTransforms) {
  for (const auto& sc : sceneCases()) {
    for (SupportMethod method :
         {SupportMethod::kStaticEquilibrium, SupportMethod::kSupportPolygon}) {
      for (const auto& frame : testing::testFrames()) {
        SCOPED_TRACE(sc.name + ", " + toString(method) + ", frame " + frame.name);
        SupportAnalysisOptions options;
        options.method = method;
        const SupportRelation r =
            analyzeSupport(testing::transformScene(sc.build(), frame.X), options);
        const Edges& expected = method == SupportMethod::kStaticEquilibrium ? sc.steq : sc.steq_sp;
        EXPECT_EQ(str(edgesOf(r)), str(expected));
        EXPECT_EQ(r.lp_status, EquilibriumStatus::kOk);
        for (const auto& o : r.objects) {
          EXPECT_EQ(o.unsupported, sc.unsupported.count(o.id) == 1) << "object " << o.id;
          if (!sc.unsupported.count(o.id)) {
            EXPECT_TRUE(o.motionless_known);
            EXPECT_TRUE(o.motionless) << "object " << o.id << " residual " << o.residual;
          }
        }
        EXPECT_EQ(r.warnings.size(), sc.unsupported.size());
      }
    }
  }
}

TEST(SupportAnalysis, SupportPolygonSolvesLpsOnlyWhereNeeded) {
  SupportAnalysisOptions options;
  options.report_motionless = false;
  const SupportRelation stack = analyzeSupport(stackOfTwo(0.0), options);
  EXPECT_EQ(stack.lp_solved, 0);
  EXPECT_FALSE(stack.find(3)->motionless_known);
  const SupportRelation lean = analyzeSupport(testing::leaningBoard(), options);
  EXPECT_GT(lean.lp_solved, 0);
  EXPECT_TRUE(lean.find(3)->outside_support_polygon);
  EXPECT_TRUE(lean.supports(2, 3));
}

TEST(SupportAnalysis, BracedObjectNeedsNoSupportAndHoldsOthers) {
  // Removal planning: with the lower box braced, the top box still rests on it, and removing
  // the table does not matter to either.
  SupportAnalysisOptions options;
  options.method = SupportMethod::kStaticEquilibrium;
  options.fixed = {2};
  const SupportRelation r = analyzeSupport(stackOfTwo(0.0), options);
  EXPECT_FALSE(r.supports(T, 2));  // braced: no supporter needed
  EXPECT_TRUE(r.supports(2, 3));
  EXPECT_TRUE(r.find(2)->fixed);
  EXPECT_FALSE(r.find(2)->unsupported);
  options.fixed = {7};
  EXPECT_THROW(analyzeSupport(stackOfTwo(0.0), options), InputError);
}

TEST(SupportAnalysis, StrictBottomUpDropsRedundantSupports) {
  // Box 3 rests wholly on box 2; its right bottom edge also touches the top of box 4, which
  // stands next to 2. Bottom-up geometry proposes (4, 3); the removal test rejects it.
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.3, 0.3, 0.1}));
  addObject(&s, 3, makeBox({0.1, 0, 0.15}, {0.1, 0.1, 0.1}));
  addObject(&s, 4, makeBox({0.3, 0, 0.05}, {0.3, 0.3, 0.1}));
  SupportAnalysisOptions options;
  const SupportRelation loose = analyzeSupport(s, options);
  EXPECT_TRUE(loose.supports(2, 3));
  EXPECT_TRUE(loose.supports(4, 3));
  options.verify_bottom_up = true;
  const SupportRelation strict = analyzeSupport(s, options);
  EXPECT_TRUE(strict.supports(T, 2));
  EXPECT_TRUE(strict.supports(T, 4));
  EXPECT_TRUE(strict.supports(2, 3));
  EXPECT_FALSE(strict.supports(4, 3));
  options.method = SupportMethod::kStaticEquilibrium;
  EXPECT_FALSE(analyzeSupport(s, options).supports(4, 3));
}

TEST(SupportAnalysis, MethodNamesRoundTrip) {
  for (SupportMethod m : {SupportMethod::kStaticEquilibrium, SupportMethod::kSupportPolygon}) {
    EXPECT_EQ(supportMethodFromString(toString(m)), m);
  }
  EXPECT_FALSE(supportMethodFromString("prob").has_value());
}

TEST(SupportAnalysis, BadInput) {
  Scene s = stackOfTwo(0.0);
  s.gravity = Vector3d::Zero();
  EXPECT_THROW(analyzeSupport(s), InputError);
  SupportAnalysisOptions bad;
  bad.bottom_up_angle = 2.0;
  EXPECT_THROW(analyzeSupport(stackOfTwo(0.0), bad), InputError);
  // One object, no table contact (the table is far below): unsupported, not a crash.
  Scene one = testing::tableScene(-1.0);
  addObject(&one, 2, makeBox({0, 0, 0.5}, {0.1, 0.1, 0.1}));
  const SupportRelation r = analyzeSupport(one);
  EXPECT_TRUE(r.edges.empty());
  EXPECT_TRUE(r.find(2)->floating);
  EXPECT_EQ(r.warnings.size(), 1u);
}

}  // namespace
}  // namespace cairn::reasoning
