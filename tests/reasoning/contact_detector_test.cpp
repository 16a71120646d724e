// Contact detection: a labelled table of pair configurations (every pair type), each at a
// touching, slightly penetrating (2 mm), just-inside (delta - 2 mm) and just-apart (delta + 2 mm)
// gap, re-run under several rigid transforms of the whole scene (in the manner of FCL's
// test_sphere_box.cpp).
#include "cairn/reasoning/contact_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>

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

constexpr double kDelta = 0.01;
constexpr double kFeatureDepth = 0.001;

Eigen::Quaterniond rot(double angle, const Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

// Area of the contact polygon, measured in the contact plane.
double regionArea(const Contact& c) {
  if (c.points.size() < 3) return 0.0;
  Vector3d sum = Vector3d::Zero();
  for (size_t i = 1; i + 1 < c.points.size(); ++i) {
    sum += (c.points[i] - c.points[0]).cross(c.points[i + 1] - c.points[0]);
  }
  return 0.5 * std::abs(sum.dot(c.normal));
}

double polygonArea(double r, int k) { return 0.5 * k * r * r * std::sin(2.0 * M_PI / k); }

// Width of the strip of a cylinder side within window w of its extreme line.
double stripWidth(double r, double w) {
  return 2.0 * r * std::sin(std::acos(1.0 - std::min(w, r) / r));
}

double window(double gap) { return kFeatureDepth + std::max(0.0, -gap); }

struct PairCase {
  std::string name;
  std::function<Scene(double gap)> build;  // z-up frame
  int a, b;                                // the pair under test (a < b)
  Vector3d normal;                         // expected, from a into b, z-up frame
  std::function<int(double gap)> points;   // expected vertex count, -1: any
  std::function<double(double gap)> area;  // expected region area, < 0: not checked
  double area_tolerance = 1e-6;
  double distance_tolerance = 1e-7;
  std::vector<double> gaps = {0.0, -0.002, kDelta - 0.002, kDelta + 0.002};
};

auto count(int n) {
  return [n](double) { return n; };
}
auto fixedArea(double a) {
  return [a](double) { return a; };
}

// Objects "in the air" have the table 1 m below them.
Scene air() { return tableScene(-1.0, 2.0); }

std::vector<PairCase> pairCases() {
  std::vector<PairCase> cases;
  const double k16 = polygonArea(0.04, 16);
  cases.push_back({"table-box face",
                   [](double g) {
                     Scene s = tableScene();
                     addObject(&s, 2, makeBox({0.1, 0.2, 0.05 + g}, {0.2, 0.1, 0.1}));
                     return s;
                   },
                   1, 2, Vector3d::UnitZ(), count(4), fixedArea(0.02)});
  cases.push_back(
      {"table-box tilted 5 deg (face within feature angle)",
       [](double g) {
         Scene s = tableScene();
         const double a = 5.0 * M_PI / 180.0;
         const double low = 0.05 * std::sin(a) + 0.05 * std::cos(a);
         addObject(&s, 2, makeBox({0, 0, low + g}, {0.2, 0.1, 0.1}, rot(a, Vector3d::UnitX())));
         return s;
       },
       1, 2, Vector3d::UnitZ(), count(4),
       [](double g) {
         // The whole face is taken; with penetration, also the sunken side wall.
         // The cap reaches up the nearly vertical side wall by the window.
         const double a = 5.0 * M_PI / 180.0;
         const double w = std::max(window(g), 0.1 * std::sin(a));
         return 0.2 * (0.1 * std::cos(a) + w * std::tan(a));
       },
       1e-5});
  cases.push_back(
      {"table-box on an edge (tilted 30 deg)",
       [](double g) {
         Scene s = tableScene();
         const double a = 30.0 * M_PI / 180.0;
         const double low = 0.05 * std::sin(a) + 0.05 * std::cos(a);
         addObject(&s, 2, makeBox({0, 0, low + g}, {0.2, 0.1, 0.1}, rot(a, Vector3d::UnitX())));
         return s;
       },
       1, 2, Vector3d::UnitZ(), count(4),
       [](double g) {
         const double a = 30.0 * M_PI / 180.0;
         return 0.2 * window(g) * (1.0 / std::tan(a) + std::tan(a));
       },
       1e-6});
  cases.push_back(
      {"table-cylinder standing",
       [](double g) {
         Scene s = tableScene();
         addObject(&s, 2, makeCylinder({0.3, 0, 0.06 + g}, Vector3d::UnitZ(), 0.04, 0.12));
         return s;
       },
       1, 2, Vector3d::UnitZ(), count(16), fixedArea(k16)});
  cases.push_back(
      {"table-cylinder lying",
       [](double g) {
         Scene s = tableScene();
         addObject(&s, 2, makeCylinder({0, 0.3, 0.04 + g}, Vector3d::UnitX(), 0.04, 0.2));
         return s;
       },
       1, 2, Vector3d::UnitZ(), count(4),
       [](double g) { return 0.2 * stripWidth(0.04, window(g)); }});
  cases.push_back({"table-cylinder on its rim (tilted 40 deg)",
                   [](double g) {
                     Scene s = tableScene();
                     const double a = 40.0 * M_PI / 180.0;
                     const Vector3d axis(0, std::sin(a), std::cos(a));
                     const double low = 0.06 * std::cos(a) + 0.04 * std::sin(a);
                     addObject(&s, 2, makeCylinder({0, 0, low + g}, axis, 0.04, 0.12));
                     return s;
                   },
                   1, 2, Vector3d::UnitZ(), count(-1), [](double) { return -1.0; }});
  cases.push_back({"table-sphere",
                   [](double g) {
                     Scene s = tableScene();
                     addObject(&s, 2, makeSphere({-0.2, 0.1, 0.05 + g}, 0.05));
                     return s;
                   },
                   1, 2, Vector3d::UnitZ(), count(1), fixedArea(0.0)});
  cases.push_back({"box-box stacked",
                   [](double g) {
                     Scene s = air();
                     addObject(&s, 2, makeBox({0, 0, 0.5}, {0.3, 0.3, 0.1}));
                     addObject(&s, 3, makeBox({0.05, 0.02, 0.6 + g}, {0.1, 0.1, 0.1}));
                     return s;
                   },
                   2, 3, Vector3d::UnitZ(), count(4), fixedArea(0.01)});
  cases.push_back({"box-box stacked, overhanging",
                   [](double g) {
                     Scene s = air();
                     addObject(&s, 2, makeBox({0, 0, 0.5}, {0.2, 0.2, 0.1}));
                     addObject(&s, 3, makeBox({0.15, 0.0, 0.6 + g}, {0.2, 0.1, 0.1}));
                     return s;
                   },
                   2, 3, Vector3d::UnitZ(), count(4), fixedArea(0.05 * 0.1)});
  cases.push_back({"box-box side by side",
                   [](double g) {
                     Scene s = air();
                     addObject(&s, 2, makeBox({0, 0, 0.5}, {0.1, 0.1, 0.1}));
                     addObject(&s, 3, makeBox({0.1 + g, 0.03, 0.52}, {0.1, 0.1, 0.1}));
                     return s;
                   },
                   2, 3, Vector3d::UnitX(), count(4), fixedArea(0.07 * 0.08)});
  cases.push_back({"box-box lower id on top",
                   [](double g) {
                     Scene s = air();
                     addObject(&s, 5, makeBox({0, 0, 0.5}, {0.3, 0.3, 0.1}));
                     addObject(&s, 4, makeBox({0, 0, 0.6 + g}, {0.1, 0.1, 0.1}));
                     return s;
                   },
                   4, 5, -Vector3d::UnitZ(), count(4), fixedArea(0.01)});
  cases.push_back(
      {"box-box crossed edges",
       [](double g) {
         Scene s = air();
         const double h = 0.05 * std::sqrt(2.0);
         addObject(&s, 2, makeBox({0, 0, 0.5}, {0.3, 0.1, 0.1}, rot(M_PI / 4, Vector3d::UnitX())));
         addObject(
             &s, 3,
             makeBox({0, 0, 0.5 + 2 * h + g}, {0.1, 0.3, 0.1}, rot(M_PI / 4, Vector3d::UnitY())));
         return s;
       },
       2, 3, Vector3d::UnitZ(), count(-1), [](double) { return -1.0; }});
  {
    PairCase c{"box-box apart at a corner (diagonal)",
               [](double g) {
                 Scene s = air();
                 addObject(&s, 2, makeBox({0, 0, 0.5}, {0.1, 0.1, 0.1}));
                 const double o = 0.1 + g / std::sqrt(2.0);
                 addObject(&s, 3, makeBox({o, o, 0.53}, {0.1, 0.1, 0.1}));
                 return s;
               },
               // The vertical edges' caps: strips of width 2 * window, 7 cm long.
               2, 3, Vector3d(1, 1, 0).normalized(), count(4),
               [](double g) { return 0.07 * 2.0 * window(g); }};
    c.gaps = {0.004, kDelta - 0.002, kDelta + 0.002};
    c.distance_tolerance = 2e-5;
    cases.push_back(c);
  }
  {
    PairCase c{
        "box-cylinder: cylinder standing on a box",
        [](double g) {
          Scene s = air();
          addObject(&s, 2, makeBox({0, 0, 0.5}, {0.3, 0.3, 0.1}));
          addObject(&s, 3, makeCylinder({0.02, -0.03, 0.61 + g}, Vector3d::UnitZ(), 0.04, 0.12));
          return s;
        },
        2,
        3,
        Vector3d::UnitZ(),
        count(16),
        fixedArea(k16)};
    c.distance_tolerance = 2e-5;
    cases.push_back(c);
  }
  {
    PairCase c{"box-cylinder: cylinder lying on a box",
               [](double g) {
                 Scene s = air();
                 addObject(&s, 2, makeBox({0, 0, 0.5}, {0.3, 0.3, 0.1}));
                 addObject(&s, 3, makeCylinder({0, 0, 0.59 + g}, Vector3d(1, 1, 0), 0.04, 0.2));
                 return s;
               },
               2,
               3,
               Vector3d::UnitZ(),
               count(4),
               [](double g) { return 0.2 * stripWidth(0.04, window(g)); }};
    c.distance_tolerance = 2e-5;
    c.area_tolerance = 2e-5;
    cases.push_back(c);
  }
  {
    PairCase c{"box-cylinder: box on a cylinder's cap",
               [](double g) {
                 Scene s = air();
                 addObject(&s, 2, makeCylinder({0, 0, 0.5}, Vector3d::UnitZ(), 0.06, 0.1));
                 addObject(&s, 3, makeBox({0.005, 0, 0.575 + g}, {0.05, 0.05, 0.05}));
                 return s;
               },
               2,
               3,
               Vector3d::UnitZ(),
               count(4),
               fixedArea(0.0025)};
    c.distance_tolerance = 2e-5;
    cases.push_back(c);
  }
  {
    PairCase c{"box-cylinder: box against a cylinder's side",
               [](double g) {
                 Scene s = air();
                 addObject(&s, 2, makeCylinder({0, 0, 0.5}, Vector3d::UnitZ(), 0.04, 0.12));
                 addObject(&s, 3, makeBox({0.04 + 0.05 + g, 0.01, 0.53}, {0.1, 0.1, 0.1}));
                 return s;
               },
               2,
               3,
               Vector3d::UnitX(),
               count(4),
               [](double g) { return 0.08 * stripWidth(0.04, window(g)); }};
    c.distance_tolerance = 2e-5;
    c.area_tolerance = 2e-5;
    cases.push_back(c);
  }
  {
    PairCase c{"cylinder-cylinder stacked coaxially",
               [](double g) {
                 Scene s = air();
                 addObject(&s, 2, makeCylinder({0, 0, 0.5}, Vector3d::UnitZ(), 0.05, 0.1));
                 addObject(&s, 3, makeCylinder({0, 0, 0.6 + g}, Vector3d::UnitZ(), 0.04, 0.1));
                 return s;
               },
               2,
               3,
               Vector3d::UnitZ(),
               count(16),
               fixedArea(k16)};
    c.distance_tolerance = 2e-5;
    cases.push_back(c);
  }
  {
    PairCase c{"cylinder-cylinder side by side",
               [](double g) {
                 Scene s = air();
                 addObject(&s, 2, makeCylinder({0, 0, 0.5}, Vector3d::UnitZ(), 0.05, 0.1));
                 addObject(&s, 3, makeCylinder({0, 0.09 + g, 0.52}, Vector3d::UnitZ(), 0.04, 0.1));
                 return s;
               },
               2,
               3,
               Vector3d::UnitY(),
               count(4),
               [](double g) { return 0.08 * stripWidth(0.04, window(g)); }};
    c.distance_tolerance = 2e-5;
    c.area_tolerance = 2e-5;
    cases.push_back(c);
  }
  {
    PairCase c{"cylinder-cylinder crossed, lying",
               [](double g) {
                 Scene s = air();
                 addObject(&s, 2, makeCylinder({0, 0, 0.5}, Vector3d::UnitX(), 0.04, 0.2));
                 addObject(&s, 3, makeCylinder({0, 0, 0.58 + g}, Vector3d::UnitY(), 0.04, 0.2));
                 return s;
               },
               2,
               3,
               Vector3d::UnitZ(),
               count(4),
               [](double g) { return std::pow(stripWidth(0.04, window(g)), 2); }};
    c.distance_tolerance = 2e-5;
    c.area_tolerance = 2e-5;
    cases.push_back(c);
  }
  cases.push_back({"box-sphere: sphere on a box",
                   [](double g) {
                     Scene s = air();
                     addObject(&s, 2, makeBox({0, 0, 0.5}, {0.3, 0.3, 0.1}));
                     addObject(&s, 3, makeSphere({0.1, 0.05, 0.6 + g}, 0.05));
                     return s;
                   },
                   2, 3, Vector3d::UnitZ(), count(1), fixedArea(0.0)});
  cases.push_back({"box-sphere: sphere on a box's edge",
                   [](double g) {
                     Scene s = air();
                     addObject(&s, 2, makeBox({0, 0, 0.5}, {0.1, 0.1, 0.1}));
                     const double r = 0.05 + g;
                     addObject(&s, 3, makeSphere({0.05 + r * 0.6, 0.0, 0.55 + r * 0.8}, 0.05));
                     return s;
                   },
                   2, 3, Vector3d(0.6, 0, 0.8), count(1), fixedArea(0.0)});
  cases.push_back({"cylinder-sphere: sphere on a cap",
                   [](double g) {
                     Scene s = air();
                     addObject(&s, 2, makeCylinder({0, 0, 0.5}, Vector3d::UnitZ(), 0.06, 0.1));
                     addObject(&s, 3, makeSphere({0.01, 0, 0.6 + g}, 0.05));
                     return s;
                   },
                   2, 3, Vector3d::UnitZ(), count(1), fixedArea(0.0)});
  cases.push_back({"cylinder-sphere: sphere against the side",
                   [](double g) {
                     Scene s = air();
                     addObject(&s, 3, makeCylinder({0, 0, 0.5}, Vector3d::UnitZ(), 0.06, 0.2));
                     addObject(&s, 2, makeSphere({0.11 + g, 0, 0.52}, 0.05));
                     return s;
                   },
                   2, 3, -Vector3d::UnitX(), count(1), fixedArea(0.0)});
  cases.push_back({"sphere-sphere",
                   [](double g) {
                     Scene s = air();
                     addObject(&s, 2, makeSphere({0, 0, 0.5}, 0.05));
                     addObject(&s, 3, makeSphere({0, 0.06, 0.5 + 0.08}, 0.05));
                     // Move 3 along the centre line so that the gap is g.
                     const Vector3d d = Vector3d(0, 0.06, 0.08).normalized();
                     s.objects[1].primitive = makeSphere(Vector3d(0, 0, 0.5) + (0.1 + g) * d, 0.05);
                     return s;
                   },
                   2, 3, Vector3d(0, 0.6, 0.8), count(1), fixedArea(0.0)});
  return cases;
}

const Contact* findPair(const std::vector<Contact>& contacts, int a, int b) {
  for (const auto& c : contacts) {
    if (c.body_a == a && c.body_b == b) return &c;
  }
  return nullptr;
}

TEST(ContactDetector, LabelledPairsUnderRigidTransforms) {
  ContactOptions options;
  options.delta = kDelta;
  options.feature_depth = kFeatureDepth;
  options.max_points = 64;  // the full regions (decimation is tested below)
  for (const auto& pc : pairCases()) {
    for (double gap : pc.gaps) {
      for (const auto& frame : testing::testFrames()) {
        SCOPED_TRACE(pc.name + ", gap " + std::to_string(gap) + ", frame " + frame.name);
        const Scene scene = testing::transformScene(pc.build(gap), frame.X);
        const std::vector<Contact> contacts = findContacts(scene, options);
        const Contact* c = findPair(contacts, pc.a, pc.b);
        if (gap >= kDelta) {
          EXPECT_EQ(c, nullptr) << "just apart must not touch";
          continue;
        }
        ASSERT_NE(c, nullptr) << "expected a contact";
        EXPECT_NEAR(c->distance, gap, pc.distance_tolerance);
        const Vector3d n = frame.X.rotation() * pc.normal.normalized();
        EXPECT_GT(c->normal.dot(n), std::cos(1e-3)) << "normal " << c->normal.transpose();
        EXPECT_NEAR(c->normal.norm(), 1.0, 1e-12);
        const int np = pc.points(gap);
        if (np >= 0) {
          EXPECT_EQ(static_cast<int>(c->points.size()), np);
        }
        EXPECT_GE(c->points.size(), 1u);
        const double area = pc.area(gap);
        if (area >= 0.0) {
          EXPECT_NEAR(regionArea(*c), area, pc.area_tolerance);
        }
        // All points lie on one plane perpendicular to the normal.
        for (const auto& p : c->points) {
          EXPECT_NEAR(c->normal.dot(p - c->points[0]), 0.0, 1e-9);
        }
      }
    }
  }
}

TEST(ContactDetector, LargeRegionsAreDecimated) {
  Scene s = tableScene();
  addObject(&s, 2, makeCylinder({0.3, 0, 0.06}, Vector3d::UnitZ(), 0.04, 0.12));
  ContactOptions options;
  options.max_points = 8;
  const auto contacts = findContacts(s, options);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].points.size(), 8u);
  // The regular 8-gon keeps 92 % of the 16-gon's area.
  EXPECT_NEAR(regionArea(contacts[0]), polygonArea(0.04, 8), 1e-9);
  options.max_points = 2;
  EXPECT_FALSE(options.isValid(nullptr));
}

TEST(ContactDetector, ObjectBeyondTheTableEdgeDoesNotTouchIt) {
  Scene s = tableScene(0.0, 0.5);
  addObject(&s, 2, makeBox({0.8, 0, 0.05}, {0.1, 0.1, 0.1}));  // beyond the hull (+1 cm margin)
  addObject(&s, 3, makeBox({0.5, 0, 0.05}, {0.1, 0.1, 0.1}));  // half on the table
  const auto contacts = findContacts(s);
  EXPECT_EQ(findPair(contacts, 1, 2), nullptr);
  const Contact* c = findPair(contacts, 1, 3);
  ASSERT_NE(c, nullptr);
  EXPECT_NEAR(regionArea(*c), 0.06 * 0.1, 1e-4);  // clipped at the grown hull (x <= 0.51)
}

TEST(ContactDetector, UnboundedTableWithoutHull) {
  Scene s = tableScene(0.0, 0.0);
  addObject(&s, 2, makeBox({5.0, 0, 0.05}, {0.1, 0.1, 0.1}));
  const auto contacts = findContacts(s);
  ASSERT_EQ(contacts.size(), 1u);
  EXPECT_EQ(contacts[0].points.size(), 4u);
}

TEST(ContactDetector, BadInputThrowsInputError) {
  Scene s = tableScene();
  addObject(&s, 2, makeBox({0, 0, 0.05}, {0.1, 0.1, 0.1}));
  addObject(&s, 2, makeBox({0.3, 0, 0.05}, {0.1, 0.1, 0.1}));
  EXPECT_THROW(findContacts(s), InputError);  // repeated id
  s.objects[1].id = 1;
  EXPECT_THROW(findContacts(s), InputError);  // the table's id
  s.objects[1].id = 3;
  Box zero = makeBox({0.3, 0, 0.05}, {0.1, 0.0, 0.1});
  s.objects[1].primitive = zero;
  EXPECT_THROW(findContacts(s), InputError);  // zero-size primitive
  s.objects[1].primitive = makeBox({0.3, 0, 0.05}, {0.1, 0.1, 0.1});
  ContactOptions bad;
  bad.delta = -1.0;
  std::string why;
  EXPECT_FALSE(bad.isValid(&why));
  EXPECT_FALSE(why.empty());
  EXPECT_THROW(findContacts(s, bad), InputError);
  EXPECT_NO_THROW(findContacts(s));
}

TEST(ContactDetector, EmptySceneHasNoContacts) { EXPECT_TRUE(findContacts(tableScene()).empty()); }

}  // namespace
}  // namespace cairn::reasoning
