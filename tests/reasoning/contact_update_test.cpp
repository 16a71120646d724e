// updateContacts (contact_detector.h) and analyzeSupport with given contacts
// (support_analysis.h): the standing-scene graph's redraws re-detect only the pairs of the
// redrawn objects; the result must be findContacts' and analyzeSupport's, exactly.
#include <gtest/gtest.h>

#include <random>

#include "cairn/core/error.h"
#include "cairn/reasoning/contact_detector.h"
#include "cairn/reasoning/support_analysis.h"
#include "scene_builders.h"

namespace cairn::reasoning {
namespace {

using testing::addObject;
using testing::makeBox;
using testing::makeCylinder;

// A 3 x 3 grid of touching boxes and standing cylinders with a box lying across each pair of
// neighbours in a row: contacts with the table, side by side and top-down.
Scene clutter() {
  Scene s = testing::tableScene();
  int id = 2;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d base(0.105 * c, 0.2 * r, 0.0);
      if ((r + c) % 2 == 0) {
        addObject(&s, id++, makeBox(base + Eigen::Vector3d(0, 0, 0.05), {0.1, 0.1, 0.1}));
      } else {
        addObject(&s, id++, makeCylinder(base + Eigen::Vector3d(0, 0, 0.05), {0, 0, 1}, 0.05, 0.1));
      }
    }
    addObject(&s, id++, makeBox({0.0525, 0.2 * r, 0.115}, {0.2, 0.06, 0.03}));
  }
  return s;
}

// Moves object k of s by a few millimetres (so that contacts appear, change or vanish).
void jiggle(Scene* s, std::size_t k, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-0.008, 0.008);
  const Eigen::Vector3d shift(u(*rng), u(*rng), u(*rng));
  Primitive& p = s->objects[k].primitive;
  p = p.transformed(Eigen::Isometry3d(Eigen::Translation3d(shift)));
}

void expectSameContacts(const std::vector<Contact>& a, const std::vector<Contact>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].body_a, b[i].body_a) << i;
    EXPECT_EQ(a[i].body_b, b[i].body_b) << i;
    EXPECT_EQ(a[i].normal, b[i].normal) << i;
    EXPECT_EQ(a[i].distance, b[i].distance) << i;
    ASSERT_EQ(a[i].points.size(), b[i].points.size()) << i;
    for (std::size_t j = 0; j < a[i].points.size(); ++j) EXPECT_EQ(a[i].points[j], b[i].points[j]);
  }
}

TEST(ContactUpdate, RedetectingTheChangedObjectsGivesFindContactsExactly) {
  Scene s = clutter();
  std::vector<Contact> contacts = findContacts(s);
  ASSERT_GT(contacts.size(), 15u);  // table, side-by-side and top-down contacts
  std::mt19937_64 rng(19);
  for (int round = 0; round < 20; ++round) {
    std::vector<int> changed;
    for (std::size_t k = 0; k < s.objects.size(); ++k) {
      if (rng() % 4 == 0) {
        jiggle(&s, k, &rng);
        changed.push_back(s.objects[k].id);
      }
    }
    changed.push_back(99);  // no such object: ignored
    contacts = updateContacts(s, contacts, changed);
    expectSameContacts(contacts, findContacts(s));
  }
}

TEST(ContactUpdate, AnalysisWithGivenContactsIsTheAnalysis) {
  Scene s = clutter();
  std::mt19937_64 rng(23);
  for (std::size_t k = 0; k < s.objects.size(); ++k) jiggle(&s, k, &rng);
  SupportAnalysisOptions options;
  options.check_rest = true;
  const SupportRelation a = analyzeSupport(s, options);
  const SupportRelation b = analyzeSupport(s, findContacts(s, options.contact), options);
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    EXPECT_EQ(a.edges[i].supporter, b.edges[i].supporter);
    EXPECT_EQ(a.edges[i].supported, b.edges[i].supported);
  }
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].at_rest, b.objects[i].at_rest);
  }
  expectSameContacts(a.contacts, b.contacts);
  // A contact naming a body that is not in the scene is bad input.
  std::vector<Contact> bad = findContacts(s, options.contact);
  bad.front().body_b = 99;
  EXPECT_THROW(analyzeSupport(s, bad, options), InputError);
}

}  // namespace
}  // namespace cairn::reasoning
