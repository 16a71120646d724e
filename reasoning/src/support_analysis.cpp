#include "cairn/reasoning/support_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>

#include "cairn/core/error.h"
#include "cairn/core/validation.h"
#include "cairn/reasoning/standing.h"
#include "convex_body.h"
#include "object_index.h"
#include "polygon2d.h"

namespace cairn::reasoning {
namespace {

class Analysis {
 public:
  Analysis(const Scene& scene, std::vector<Contact> contacts,
           const SupportAnalysisOptions& options)
      : scene_(scene),
        options_(options),
        eq_(scene, std::move(contacts), options.equilibrium),
        contacts_(eq_.contacts()) {
    rel_.method = options.method;
    rel_.objects.reserve(scene.objects.size());
    index_.reset(scene.objects.size());
    for (const auto& o : scene.objects) {
      ObjectSupport s;
      s.id = o.id;
      index_.add(o.id, static_cast<int>(rel_.objects.size()));
      rel_.objects.push_back(s);
    }
    index_.finish();  // the ids are unique (validateScene)
    for (int id : options.fixed) {
      const int i = find(id);
      throwInputErrorUnless(i >= 0, "fixed object " + std::to_string(id) + " is not in the scene");
      rel_.objects[i].fixed = true;
    }
    std::vector<int> degree(rel_.objects.size(), 0);
    for (const auto& c : contacts_) {
      if (c.body_a != kTableId) ++degree[at(c.body_a)];
      ++degree[at(c.body_b)];
    }
    for (size_t i = 0; i < rel_.objects.size(); ++i) rel_.objects[i].floating = degree[i] == 0;
    for (const auto& c : contacts_) {
      if (!interpenetrates(c, options.contact)) continue;
      rel_.objects[at(c.body_a)].interpenetrated.push_back(c.body_b);
      rel_.objects[at(c.body_b)].interpenetrated.push_back(c.body_a);
    }
    for (auto& s : rel_.objects) std::sort(s.interpenetrated.begin(), s.interpenetrated.end());
  }

  SupportRelation run() {
    if (options_.method == SupportMethod::kStaticEquilibrium) {
      runStaticEquilibrium();
    } else {
      runSupportPolygon();
    }
    finish();
    return std::move(rel_);
  }

 private:
  // The scene index of object `id`, or -1.
  int find(int id) const { return index_.find(id); }
  // The same for an id that must be in the scene (std::out_of_range otherwise, as map::at).
  int at(int id) const {
    const int i = find(id);
    if (i < 0) throw std::out_of_range("support analysis: object " + std::to_string(id));
    return i;
  }

  bool movable(int id) const {
    const int i = find(id);
    return i >= 0 && !rel_.objects[i].fixed;
  }

  void note(const EquilibriumResult& r) {
    rel_.lp_solved += r.lp_solved;
    rel_.lp_certified += r.lp_certified;
    if (!r.ok()) {
      rel_.lp_status = EquilibriumStatus::kLpFailed;
      rel_.warnings.push_back("equilibrium LP failed: " + r.message);
    }
  }

  // The full-scene equilibrium, for every object or only for `only` (locally around them when
  // neighborhood >= 0). `report`: store it as the objects' motionless state.
  void solveFull(const std::vector<int>& only, int neighborhood, bool report = true) {
    EquilibriumQuery q;
    q.fixed = options_.fixed;
    q.only = only;
    q.neighborhood = neighborhood;
    full_ = eq_.check(q);
    note(full_);
    if (!report) return;
    for (const auto& oe : full_.objects) {
      ObjectSupport& s = rel_.objects[at(oe.id)];
      if (oe.evaluated) {
        s.motionless_known = true;
        s.motionless = oe.motionless;
        s.residual = oe.residual;
      }
    }
  }

  // The steq test for supporter a and candidates bs (all touching a): returns those b that are
  // motionless in the scene but not once a is removed. A local check (neighborhood >= 0) of a b
  // whose load stands with its weights (loadStands) lets what rests on b move in the removal
  // LP too (appendCarried); the others' removal LP is that of the scene's check, without a.
  std::vector<int> removalTest(int a, const std::vector<int>& bs, int neighborhood = -1) {
    std::vector<int> relaxed, loaded;
    std::vector<int> load;
    for (int b : bs) {
      if (!full_.motionless(b)) continue;
      bool moves = neighborhood >= 0 && loadStands(b);
      if (moves) {  // a load other than a and what rests on it
        loadOf(b, a, &load);
        moves = load.size() > 1;
      }
      (moves ? loaded : relaxed).push_back(b);
    }
    // Each solution implies removal LPs of its own model only.
    dropImpliedMotionless(full_, a, &relaxed);
    dropImpliedMotionless(loads_, a, &loaded);
    std::vector<int> out;
    for (const std::vector<int>* wanted : {&relaxed, &loaded}) {
      if (wanted->empty()) continue;
      EquilibriumQuery q;
      q.removed = {a};
      q.fixed = options_.fixed;
      q.only = *wanted;
      if (wanted == &loaded) appendCarried(a, &q.only);
      q.neighborhood = neighborhood;
      // A fixed supporter that is removed is no longer fixed.
      q.fixed.erase(std::remove(q.fixed.begin(), q.fixed.end(), a), q.fixed.end());
      const EquilibriumResult r = eq_.check(q);
      note(r);
      for (int b : *wanted) {
        if (!r.motionless(b)) out.push_back(b);
      }
    }
    return out;
  }

  // Appends to `ids` the movable objects that rest on them, directly or through others (their
  // bottom-up contacts, runSupportPolygon's carried_ lists), not through `removed` (kTableId:
  // none).
  void appendCarried(int removed, std::vector<int>* ids) const {
    for (size_t k = 0; k < ids->size(); ++k) {  // grows as the closure is found
      for (int up : carried_[at((*ids)[k])]) {
        if (up == removed || !movable(up)) continue;
        if (std::find(ids->begin(), ids->end(), up) == ids->end()) ids->push_back(up);
      }
    }
  }

  // *load = b and what rests on it, directly or through others, not through `removed`
  // (appendCarried; kTableId: none).
  void loadOf(int b, int removed, std::vector<int>* load) const {
    load->assign(1, b);
    appendCarried(removed, load);
  }

  // Whether checked object b carries something and stands with its load moving
  // (decideLoads).
  bool loadStands(int b) const {
    const int i = at(b);
    return i < static_cast<int>(load_stands_.size()) && load_stands_[i] != 0;
  }

  // A local check (neighborhood >= 0) holds the objects beyond its hops fixed, and a fixed
  // object takes any force: one that rests on the checked object b presses on it as hard as
  // the LP likes and holds it by friction or as a clamp. A block on one end of a board keeps
  // the board level however little it weighs, and so the removal of its counterweight never
  // lets the board tip. What rests on b presses with no more than its weight (and what it
  // carries); but the fitted weights are uncertain (hidden extents), and the relaxed check is
  // what lets a scene of misjudged weights stand as the camera saw it. So: for each b in `bs`
  // (motionless in full_) that carries something, one more local check in which what rests on
  // it moves; where b and its whole load are motionless in it, the load's weights explain that
  // b stands, and b's removal tests use that model (load_stands_); elsewhere they keep the
  // relaxed one.
  void decideLoads(const std::vector<int>& bs, int neighborhood) {
    load_stands_.assign(rel_.objects.size(), 0);
    EquilibriumQuery q;
    q.fixed = options_.fixed;
    q.neighborhood = neighborhood;
    for (int b : bs) {
      if (full_.motionless(b) && !carried_[at(b)].empty()) q.only.push_back(b);
    }
    if (q.only.empty()) return;
    const std::vector<int> loaded = q.only;
    appendCarried(kTableId, &q.only);
    loads_ = eq_.check(q);
    note(loads_);
    std::vector<int> load;
    for (int b : loaded) {
      loadOf(b, kTableId, &load);
      const bool stands = std::all_of(load.begin(), load.end(),
                                      [&](int id) { return loads_.motionless(id); });
      load_stands_[at(b)] = stands ? 1 : 0;
    }
  }

  // Removes from `wanted` (objects motionless in `ref`, full_ or loads_) those whose removal
  // LP is implied to find them motionless once `a` is removed, component by component of
  // `ref`, a check whose movable objects include the removal query's: when in `ref`
  // the contacts of `a` with the component carry no force and the component's total residual
  // is at most half the tolerance (< 1), ref's solution without `a`'s contacts is feasible
  // for the removal LP of every part of the component (the removal query fixes more objects
  // and drops a's rows and columns only), with a total slack <= tolerance / 2; so each part is
  // grounded (an ungrounded part has an object with residual >= 1) and each of its objects
  // has a residual <= tolerance / 2. A component is dropped only when all its wanted objects
  // are implied: the removal LPs of the other components do not change (objects of different
  // components of `ref` are not connected through movable objects in the removal query).
  void dropImpliedMotionless(const EquilibriumResult& ref, int a,
                             std::vector<int>* wanted) const {
    const double tolerance = options_.equilibrium.tolerance;
    if (!(tolerance < 1.0) || ref.contact_force.size() != contacts_.size()) return;
    auto componentOf = [&](int id) {
      if (id == kTableId) return -1;
      return ref.objects[at(id)].component;
    };
    // (component of ref, all its wanted objects implied); a few components
    std::vector<std::pair<int, bool>> implied;
    auto impliedOf = [&](int comp) {
      return std::find_if(implied.begin(), implied.end(),
                          [comp](const auto& c) { return c.first == comp; });
    };
    for (int b : *wanted) {
      const int comp = componentOf(b);
      if (comp < 0) return;  // not expected: b is motionless in ref
      if (impliedOf(comp) != implied.end()) continue;
      bool ok = true;
      double total = 0.0;
      for (const auto& o : ref.objects) {
        if (o.component == comp) total += o.residual;
      }
      ok = total <= 0.5 * tolerance;
      for (size_t k = 0; ok && k < contacts_.size(); ++k) {
        const Contact& c = contacts_[k];
        if (c.body_a != a && c.body_b != a) continue;
        const int other = c.body_a == a ? c.body_b : c.body_a;
        const bool acts = componentOf(a) == comp || componentOf(other) == comp;
        if (acts && !(ref.contact_force[k] == 0.0)) ok = false;
      }
      implied.emplace_back(comp, ok);
    }
    wanted->erase(std::remove_if(wanted->begin(), wanted->end(),
                                 [&](int b) { return impliedOf(componentOf(b))->second; }),
                  wanted->end());
  }

  // Adds the edge a -> b unless there is one (the first kind stays).
  void addEdge(int a, int b, SupportEdge::Kind kind) {
    const auto it = std::find_if(edges_.begin(), edges_.end(), [&](const SupportEdge& e) {
      return e.supporter == a && e.supported == b;
    });
    if (it != edges_.end()) return;
    SupportEdge e;
    e.supporter = a;
    e.supported = b;
    e.kind = kind;
    edges_.push_back(e);
  }

  void runStaticEquilibrium() {
    solveFull({}, -1);
    if (restOnly()) return;  // the verdicts are the full LP's
    std::map<int, std::vector<int>> touching;  // a -> movable bodies it touches
    for (const auto& c : contacts_) {
      if (movable(c.body_b)) touching[c.body_a].push_back(c.body_b);
      if (c.body_a != kTableId && movable(c.body_a)) touching[c.body_b].push_back(c.body_a);
    }
    for (const auto& [a, bs] : touching) {
      for (int b : removalTest(a, bs)) addEdge(a, b, SupportEdge::Kind::kRemoval);
    }
  }

  // runSupportPolygon's per-object lists (one analysis per Monte Carlo sample: their storage is
  // this thread's, reused from sample to sample).
  struct PolygonStep {
    std::vector<detail::Polygon2> bottom_points;
    std::vector<std::vector<int>> bottom_supporters, touching;
    std::vector<std::vector<int>> carried;  // per object: the ids resting on it (bottom-up)
    detail::PolygonScratch polygon_scratch;
  };
  [[gnu::noinline]] static PolygonStep& polygonStep() {
    thread_local PolygonStep step;
    return step;
  }

  void runSupportPolygon() {
    const Eigen::Vector3d g = scene_.gravity.normalized();
    const Eigen::Vector3d up = -g;
    const double cos_bu = std::cos(options_.bottom_up_angle);
    Eigen::Vector3d t1, t2;
    detail::planeBasis(g, Eigen::Vector3d(0.31, 0.57, 0.76), &t1, &t2);
    const size_t n = rel_.objects.size();
    // Per object: the points of its bottom contacts, its bottom supporters and the bodies it
    // touches (few each: small vectors, not sets).
    PolygonStep& step = polygonStep();
    auto fresh = [n](auto* lists) {
      if (lists->size() < n) lists->resize(n);
      for (size_t i = 0; i < n; ++i) (*lists)[i].clear();
    };
    fresh(&step.bottom_points);
    fresh(&step.bottom_supporters);
    fresh(&step.touching);
    fresh(&step.carried);
    std::vector<detail::Polygon2>& bottom_points = step.bottom_points;
    std::vector<std::vector<int>>& bottom_supporters = step.bottom_supporters;
    std::vector<std::vector<int>>& touching = step.touching;
    auto insert = [](std::vector<int>* v, int id) {
      if (std::find(v->begin(), v->end(), id) == v->end()) v->push_back(id);
    };
    for (const auto& c : contacts_) {
      const double along = c.normal.dot(up);
      auto addBottom = [&](int lower, int upper) {
        const int u = at(upper);
        insert(&bottom_supporters[u], lower);
        if (lower != kTableId) insert(&step.carried[at(lower)], upper);
        for (const auto& p : c.points) bottom_points[u].emplace_back(t1.dot(p), t2.dot(p));
        addEdge(lower, upper, SupportEdge::Kind::kBottomUp);
      };
      if (movable(c.body_b) && along >= cos_bu) addBottom(c.body_a, c.body_b);
      if (c.body_a != kTableId && movable(c.body_a) && -along >= cos_bu) {
        addBottom(c.body_b, c.body_a);
      }
      if (c.body_a != kTableId) insert(&touching[at(c.body_a)], c.body_b);
      insert(&touching[at(c.body_b)], c.body_a);
    }
    // The pairs (A, B) to test, with their kind: top-down candidates A touching B where B's
    // centre of mass is outside its support polygon, then (verify_bottom_up) the bottom-up
    // edges, whose kind replaces a candidate's.
    using Tested = std::pair<std::pair<int, int>, SupportEdge::Kind>;
    std::vector<Tested> tested;
    for (size_t i = 0; i < n; ++i) {
      const auto& o = scene_.objects[i];
      if (!movable(o.id) || rel_.objects[i].floating) continue;
      detail::Polygon2& polygon = bottom_points[i];  // not needed after its hull
      detail::convexHullInPlace(&polygon, 1e-6, &step.polygon_scratch);
      const Eigen::Vector3d c = o.primitive.center();
      const double inside = detail::signedDistanceInside(polygon, {t1.dot(c), t2.dot(c)});
      if (inside >= options_.polygon_margin) continue;
      rel_.objects[i].outside_support_polygon = true;
      const auto& below = bottom_supporters[i];
      for (int a : touching[i]) {
        if (std::find(below.begin(), below.end(), a) == below.end()) {
          tested.push_back({{a, o.id}, SupportEdge::Kind::kTopDown});
        }
      }
    }
    const int hood = options_.neighborhood;
    if (options_.report_motionless) solveFull({}, -1);
    // check_rest: every object outside its polygon needs its equilibrium (at_rest), also those
    // without a top-down candidate (only bottom supporters touch them).
    std::vector<int> rest_checked;
    if (options_.check_rest && !options_.report_motionless) {
      for (size_t i = 0; i < n; ++i) {
        if (rel_.objects[i].outside_support_polygon) rest_checked.push_back(scene_.objects[i].id);
      }
    }
    // Step 3: B's equilibrium in the scene (one LP over all candidates' neighbourhoods), then
    // one removal LP per supporter A for its candidates B that are motionless.
    if (options_.verify_bottom_up) {
      for (const SupportEdge& e : edges_) {
        tested.push_back({{e.supporter, e.supported}, SupportEdge::Kind::kBottomUp});
      }
    }
    if (tested.empty()) {
      if (!rest_checked.empty()) solveFull(rest_checked, hood);
      return;
    }
    // In (A, B) order, one entry per pair: the last added (a bottom-up edge over a candidate).
    std::stable_sort(tested.begin(), tested.end(),
                     [](const Tested& x, const Tested& y) { return x.first < y.first; });
    size_t unique = 0;
    for (size_t i = 0; i < tested.size(); ++i) {
      if (i + 1 < tested.size() && tested[i + 1].first == tested[i].first) continue;
      tested[unique++] = tested[i];
    }
    tested.resize(unique);
    if (hood >= 0 || !options_.report_motionless) {
      std::vector<int> checked;
      checked.reserve(tested.size());
      for (const Tested& t : tested) checked.push_back(t.first.second);
      checked.insert(checked.end(), rest_checked.begin(), rest_checked.end());
      std::sort(checked.begin(), checked.end());
      checked.erase(std::unique(checked.begin(), checked.end()), checked.end());
      solveFull(checked, hood, /*report=*/!options_.report_motionless);
    }
    if (restOnly()) return;  // the verdicts are known: no removal tests
    if (hood >= 0) {
      // The B whose removal test of some A would move a load (other than A and what rests on
      // it): for the others both models give the same removal LPs.
      carried_ = step.carried.data();
      std::vector<int> checked, load;
      for (const Tested& t : tested) {
        loadOf(t.first.second, t.first.first, &load);
        if (load.size() > 1) checked.push_back(t.first.second);
      }
      std::sort(checked.begin(), checked.end());
      checked.erase(std::unique(checked.begin(), checked.end()), checked.end());
      decideLoads(checked, hood);
    }
    std::vector<std::pair<int, int>> falls;  // B motionless, but not once A is removed
    std::vector<int> bs;
    for (size_t i = 0; i < tested.size();) {  // per supporter A, its B in order
      const int a = tested[i].first.first;
      bs.clear();
      for (; i < tested.size() && tested[i].first.first == a; ++i) {
        bs.push_back(tested[i].first.second);
      }
      for (int b : removalTest(a, bs, hood)) falls.emplace_back(a, b);
    }
    std::sort(falls.begin(), falls.end());
    for (const Tested& t : tested) {
      const bool edge = std::binary_search(falls.begin(), falls.end(), t.first);
      const int a = t.first.first, b = t.first.second;
      if (t.second == SupportEdge::Kind::kTopDown && edge) addEdge(a, b, t.second);
      if (t.second == SupportEdge::Kind::kBottomUp && !edge) {
        edges_.erase(std::remove_if(edges_.begin(), edges_.end(),
                                    [&](const SupportEdge& e) {
                                      return e.supporter == a && e.supported == b;
                                    }),
                     edges_.end());
      }
    }
  }

  // ObjectSupport::at_rest (the definition is in standing.h).
  void decideAtRest(ObjectSupport* s) const {
    if (s->fixed) {
      s->at_rest_known = s->at_rest = true;
    } else if (s->floating) {
      s->at_rest_known = true;
      s->at_rest = false;
    } else if (options_.method == SupportMethod::kSupportPolygon && !s->outside_support_polygon) {
      s->at_rest_known = s->at_rest = true;
    } else if (s->motionless_known) {
      s->at_rest_known = true;
      s->at_rest = s->motionless;
    }
  }

  // Only the at-rest verdicts are wanted (SupportAnalysisOptions::rest_only).
  bool restOnly() const { return options_.check_rest && options_.rest_only; }

  void finish() {
    if (restOnly()) {  // no edges, so nothing is reported unsupported
      edges_.clear();
      for (auto& s : rel_.objects) decideAtRest(&s);
      rel_.contacts = std::move(eq_).releaseContacts();
      return;
    }
    std::sort(edges_.begin(), edges_.end());
    std::vector<int> supported;
    for (const SupportEdge& e : edges_) supported.push_back(e.supported);
    std::sort(supported.begin(), supported.end());
    rel_.edges = std::move(edges_);
    for (auto& s : rel_.objects) {
      decideAtRest(&s);
      if (s.fixed) continue;
      s.unsupported = !std::binary_search(supported.begin(), supported.end(), s.id);
      if (s.floating) {
        rel_.warnings.push_back("object " + std::to_string(s.id) +
                                " touches nothing (floating): unsupported");
      } else if (s.unsupported) {
        std::string w = "object " + std::to_string(s.id) + " has no supporter";
        if (s.motionless_known && !s.motionless) {
          char residual[32];  // as an ostream prints it (%g)
          std::snprintf(residual, sizeof residual, "%g", s.residual);
          w += std::string(" (not motionless: residual ") + residual + ")";
        }
        rel_.warnings.push_back(std::move(w));
      }
    }
    rel_.contacts = std::move(eq_).releaseContacts();  // the last use of eq_ and contacts_
  }

  const Scene& scene_;
  const SupportAnalysisOptions& options_;
  EquilibriumCheck eq_;
  const std::vector<Contact>& contacts_;  // eq_'s
  EquilibriumResult full_;
  SupportRelation rel_;
  detail::ObjectIndex index_;       // id -> scene index
  std::vector<SupportEdge> edges_;  // one per (supporter, supported)
  // steq-sp, local checks: per object (scene index), the ids resting on it (runSupportPolygon's
  // lists), and whether its load stands (decideLoads)
  const std::vector<int>* carried_ = nullptr;
  std::vector<char> load_stands_;
  EquilibriumResult loads_;  // decideLoads' check
};

}  // namespace

const char* toString(SupportMethod method) {
  switch (method) {
    case SupportMethod::kStaticEquilibrium:
      return "steq";
    case SupportMethod::kSupportPolygon:
      return "steq-sp";
  }
  return "unknown";
}

std::optional<SupportMethod> supportMethodFromString(std::string_view name) {
  if (name == "steq") return SupportMethod::kStaticEquilibrium;
  if (name == "steq-sp") return SupportMethod::kSupportPolygon;
  return std::nullopt;
}

bool SupportAnalysisOptions::isValid(std::string* why) const {
  if (!contact.isValid(why)) return false;
  if (!equilibrium.isValid(why)) return false;
  if (!(bottom_up_angle >= 0.0 && bottom_up_angle < M_PI / 2)) {
    return fail(why, "support bottom_up_angle must be in [0, pi/2)");
  }
  if (!std::isfinite(polygon_margin)) return fail(why, "support polygon_margin must be finite");
  if (neighborhood < -1) return fail(why, "support neighborhood must be >= -1");
  for (int id : fixed) {
    if (id < 2) return fail(why, "support fixed ids must be object ids (>= 2)");
  }
  return true;
}

bool SupportRelation::supports(int a, int b) const {
  SupportEdge key;
  key.supporter = a;
  key.supported = b;
  return std::binary_search(edges.begin(), edges.end(), key);
}

const ObjectSupport* SupportRelation::find(int id) const {
  for (const auto& o : objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

namespace {

// analyzeSupport's checks of its input. @throws InputError.
void checkAnalysisInput(const Scene& scene, const SupportAnalysisOptions& options) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("support analysis options: " + why);
  validateScene(scene);
  if (!(scene.gravity.norm() > 1e-9)) throw InputError("scene gravity must be non-zero");
}

}  // namespace

SupportRelation analyzeSupport(const Scene& scene, const SupportAnalysisOptions& options) {
  checkAnalysisInput(scene, options);
  return Analysis(scene, findContacts(scene, options.contact), options).run();
}

SupportRelation analyzeSupport(const Scene& scene, std::vector<Contact> contacts,
                               const SupportAnalysisOptions& options) {
  checkAnalysisInput(scene, options);
  return Analysis(scene, std::move(contacts), options).run();
}

}  // namespace cairn::reasoning
