#include "cairn/reasoning/equilibrium_check.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <string>

#include "cairn/core/error.h"
#include "cairn/core/validation.h"
#include "convex_body.h"
#include "equilibrium_lp.h"

namespace cairn::reasoning {
namespace {

// Per-thread work space of check(): one analysis per Monte Carlo sample asks several checks,
// so the per-query flags and components are reused instead of allocated per query (the LPs'
// buffers are EquilibriumLp's).
struct Scratch {
  std::vector<char> removed, fixed, wanted, grounded, selected;  // per object of a query
  std::vector<int> parent, hops, frontier;
  std::vector<std::vector<int>> members, component_contacts;
  std::vector<double> bounds;  // relaxation bounds
  std::vector<int> one, touching;
};

// This thread's Scratch. Out of line: references into a thread_local object that the compiler
// can see through cost a TLS address lookup at every use in the LP-building loops.
[[gnu::noinline]] Scratch& threadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

struct EquilibriumCheck::Impl : detail::EquilibriumData {};

bool EquilibriumOptions::isValid(std::string* why) const {
  if (!(std::isfinite(friction) && friction >= 0.0)) {
    return fail(why, "equilibrium friction must be >= 0");
  }
  if (cone_edges < 4 || cone_edges > 64) {
    return fail(why, "equilibrium cone_edges must be in [4, 64]");
  }
  if (!(std::isfinite(density) && density > 0.0)) {
    return fail(why, "equilibrium density must be > 0");
  }
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) {
    return fail(why, "equilibrium tolerance must be > 0");
  }
  if (max_iterations < 0) return fail(why, "equilibrium max_iterations must be >= 0");
  return true;
}

const ObjectEquilibrium* EquilibriumResult::find(int id) const {
  for (const auto& o : objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

bool EquilibriumResult::motionless(int id) const {
  const ObjectEquilibrium* o = find(id);
  return o && o->evaluated && o->motionless;
}

EquilibriumCheck::EquilibriumCheck(const Scene& scene, std::vector<Contact> contacts,
                                   const EquilibriumOptions& options)
    : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!options.isValid(&why)) throw InputError("equilibrium options: " + why);
  const double g = scene.gravity.norm();
  // The checks below run for every sampled scene: their messages are built only on failure.
  if (!(scene.gravity.allFinite() && g > 1e-9)) {
    throw InputError("scene gravity must be a finite non-zero vector");
  }
  Impl& m = *impl_;
  m.options = options;
  m.g_unit = scene.gravity / g;
  m.objects.reserve(scene.objects.size());
  m.index_of.reset(scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const auto& o = scene.objects[i];
    detail::ObjectData d;
    d.id = o.id;
    d.center = o.primitive.center();
    d.weight = o.primitive.volume() * options.density * g;
    d.length = std::max(detail::boundingRadius(o.primitive), 1e-6);
    if (!(std::isfinite(d.weight) && d.weight > 0.0)) {
      throw InputError("scene object " + std::to_string(o.id) + " has no positive mass");
    }
    if (!d.center.allFinite()) {
      throw InputError("scene object " + std::to_string(o.id) + " has a non-finite centre");
    }
    m.index_of.add(o.id, static_cast<int>(i));
    m.objects.push_back(d);
  }
  m.index_of.finish();  // of repeated ids the last object counts
  const int k = options.cone_edges;
  double cos_phi[64], sin_phi[64];  // cone_edges <= 64 (isValid)
  for (int j = 0; j < k; ++j) {
    const double phi = 2.0 * M_PI * j / k;
    cos_phi[j] = std::cos(phi);
    sin_phi[j] = std::sin(phi);
  }
  m.prepared.reserve(contacts.size());
  m.edges.reserve(contacts.size() * k);
  for (const auto& c : contacts) {
    detail::PreparedContact pc;
    auto indexOf = [&](int id) {
      if (id == kTableId) return -1;
      const int i = m.indexOf(id);
      if (i < 0) throw InputError("contact names unknown body " + std::to_string(id));
      return i;
    };
    pc.a = indexOf(c.body_a);
    pc.b = indexOf(c.body_b);
    if (pc.b < 0) throw InputError("contact body_b must be an object");
    const Eigen::Vector3d n = c.normal.normalized();
    if (!n.allFinite()) throw InputError("contact normal is not finite");
    for (const auto& p : c.points) {
      if (!p.allFinite()) {
        throw InputError("contact " + std::to_string(c.body_a) + "-" + std::to_string(c.body_b) +
                         " has a point that is not finite");
      }
    }
    // Cone edges start at the direction of gravity along the plane, so the cone does not
    // depend on the scene frame.
    Eigen::Vector3d t1, t2;
    detail::planeBasis(n, m.g_unit, &t1, &t2);
    pc.edge0 = static_cast<int>(m.edges.size());
    for (int j = 0; j < k; ++j) {
      m.edges.push_back((n + options.friction * (cos_phi[j] * t1 + sin_phi[j] * t2)).normalized());
    }
    m.prepared.push_back(pc);
  }
  m.contacts = std::move(contacts);
  for (size_t i = 0; i < m.contacts.size(); ++i) m.prepared[i].points = &m.contacts[i].points;
}

EquilibriumCheck::~EquilibriumCheck() = default;
EquilibriumCheck::EquilibriumCheck(EquilibriumCheck&&) noexcept = default;
EquilibriumCheck& EquilibriumCheck::operator=(EquilibriumCheck&&) noexcept = default;

const std::vector<Contact>& EquilibriumCheck::contacts() const { return impl_->contacts; }

std::vector<Contact> EquilibriumCheck::releaseContacts() && {
  impl_->prepared.clear();
  return std::move(impl_->contacts);
}

EquilibriumResult EquilibriumCheck::check(const EquilibriumQuery& query) const {
  const Impl& m = *impl_;
  const int n = static_cast<int>(m.objects.size());
  EquilibriumResult result;
  result.objects.resize(n);
  result.contact_force.assign(m.prepared.size(), -1.0);
  // The per-query flags live in this thread's scratch (one check after another).
  Scratch& scratch = threadScratch();
  std::vector<char>& removed = scratch.removed;
  std::vector<char>& fixed = scratch.fixed;
  std::vector<char>& wanted = scratch.wanted;
  removed.assign(n, 0);
  fixed.assign(n, 0);
  wanted.assign(n, 0);
  bool table_removed = false;
  auto mark = [&](const std::vector<int>& ids, std::vector<char>* flags) {
    for (int id : ids) {
      if (id == kTableId && flags == &removed) table_removed = true;
      const int i = m.indexOf(id);
      if (i >= 0) (*flags)[i] = 1;
    }
  };
  mark(query.removed, &removed);
  mark(query.fixed, &fixed);
  mark(query.only, &wanted);
  for (int i = 0; i < n; ++i) {
    result.objects[i].id = m.objects[i].id;
    if (fixed[i] && !removed[i]) {
      result.objects[i].motionless = true;
      result.objects[i].grounded = true;
    }
  }
  auto movable = [&](int i) { return i >= 0 && !removed[i] && !fixed[i]; };
  auto isFixed = [&](int i) { return i < 0 ? !table_removed : (!removed[i] && fixed[i]); };
  auto active = [&](const detail::PreparedContact& c) {
    const bool a_present = c.a < 0 ? !table_removed : !removed[c.a];
    return a_present && !removed[c.b];
  };
  if (query.neighborhood >= 0 && !query.only.empty()) {
    // A local check: objects more than `neighborhood` contact hops from the wanted ones are
    // held fixed.
    std::vector<int>& hops = scratch.hops;
    std::vector<int>& frontier = scratch.frontier;
    hops.assign(n, -1);
    frontier.clear();
    for (int i = 0; i < n; ++i) {
      if (wanted[i] && movable(i)) {
        hops[i] = 0;
        frontier.push_back(i);
      }
    }
    for (int h = 1; h <= query.neighborhood && !frontier.empty(); ++h) {
      std::vector<int> next;
      for (const auto& c : m.prepared) {
        if (!active(c) || !movable(c.a) || !movable(c.b)) continue;
        for (auto [x, y] : {std::pair<int, int>{c.a, c.b}, std::pair<int, int>{c.b, c.a}}) {
          if (hops[x] == h - 1 && hops[y] < 0) {
            hops[y] = h;
            next.push_back(y);
          }
        }
      }
      frontier.swap(next);
    }
    for (int i = 0; i < n; ++i) {
      if (movable(i) && hops[i] < 0) fixed[i] = 1;
    }
  }

  // Components of the movable objects.
  std::vector<int>& parent = scratch.parent;
  parent.resize(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& c : m.prepared) {
    if (active(c) && movable(c.a) && movable(c.b)) {
      parent[findRoot(parent, c.a)] = findRoot(parent, c.b);
    }
  }
  std::vector<char>& grounded = scratch.grounded;
  grounded.assign(n, 0);
  for (const auto& c : m.prepared) {
    if (!active(c)) continue;
    if (movable(c.b) && isFixed(c.a)) grounded[findRoot(parent, c.b)] = 1;
    if (movable(c.a) && isFixed(c.b)) grounded[findRoot(parent, c.a)] = 1;
  }
  std::vector<char>& selected = scratch.selected;
  selected.assign(n, query.only.empty() ? 1 : 0);
  if (!query.only.empty()) {
    for (int i = 0; i < n; ++i) {
      if (wanted[i] && movable(i)) selected[findRoot(parent, i)] = 1;
    }
  }
  auto& members = scratch.members;
  auto& component_contacts = scratch.component_contacts;
  if (static_cast<int>(members.size()) < n) {
    members.resize(n);
    component_contacts.resize(n);
  }
  for (int i = 0; i < n; ++i) {
    members[i].clear();
    component_contacts[i].clear();
  }
  for (int i = 0; i < n; ++i) {
    if (movable(i)) members[findRoot(parent, i)].push_back(i);
  }
  for (int ci = 0; ci < static_cast<int>(m.prepared.size()); ++ci) {
    const auto& c = m.prepared[ci];
    if (!active(c)) continue;
    const int i = movable(c.b) ? c.b : (movable(c.a) ? c.a : -1);
    if (i >= 0) component_contacts[findRoot(parent, i)].push_back(ci);
  }

  // Certificates from earlier bases decide as CLP would (lp_certificate.h); with an iteration
  // limit every LP goes to CLP, whose failures are then reported as before.
  const bool reuse_bases = m.options.reuse_bases && m.options.max_iterations == 0;
  std::string failures;
  using Outcome = detail::LpOutcome;
  detail::EquilibriumLp& lp = detail::threadEquilibriumLp();
  // The LP of the objects `mem` with the contacts `contacts` (equilibrium_lp.h).
  auto solveLp = [&](const std::vector<int>& mem, const std::vector<int>& contacts,
                     const detail::MovableSet& is_movable, bool certify, bool solve) {
    return lp.solve(m, mem, contacts, is_movable, reuse_bases, certify, solve, &result, &failures);
  };
  const detail::MovableSet movable_set{&removed, &fixed};

  // CLP reaches its optimum within its primal / dual tolerances (1e-7 per row): a lower bound
  // this far above the threshold decides as CLP's solution would (as in lp_certificate.cpp).
  constexpr double kClpSlack = 1e-5;
  for (int root = 0; root < n; ++root) {
    const auto& mem = members[root];
    if (mem.empty() || !selected[root]) continue;
    for (int i : mem) {
      result.objects[i].evaluated = true;
      result.objects[i].grounded = grounded[root] != 0;
      result.objects[i].component = root;
    }
    if (!grounded[root]) {
      // Nothing fixed holds the component: under gravity it falls.
      for (int i : mem) {
        result.objects[i].motionless = false;
        result.objects[i].residual = 1.0;
      }
      continue;
    }
    const auto& contacts = component_contacts[root];
    const int k = static_cast<int>(mem.size());
    // verdicts_only: before CLP, lower bounds from the single-object relaxations (see
    // EquilibriumOptions::verdicts_only).
    const bool relax = m.options.verdicts_only && reuse_bases && k > 1;
    Outcome outcome = solveLp(mem, contacts, movable_set, reuse_bases, !relax);
    if (outcome == Outcome::kUndecided) {
      const size_t failures_before = failures.size();
      std::vector<double>& bounds = scratch.bounds;
      bounds.clear();
      for (int j : mem) {
        std::vector<int>& one = scratch.one;
        std::vector<int>& touching = scratch.touching;
        one.assign(1, j);
        touching.clear();
        for (int ci : contacts) {
          if (m.prepared[ci].a == j || m.prepared[ci].b == j) touching.push_back(ci);
        }
        const Outcome o =
            solveLp(one, touching, detail::MovableSet{nullptr, nullptr, j}, /*certify=*/true,
                    /*solve=*/true);
        if (o != Outcome::kDecided || !(lp.residual()[0] > m.options.tolerance + kClpSlack)) {
          failures.resize(failures_before);  // a relaxation is no LP of the query
          break;
        }
        bounds.push_back(lp.residual()[0]);
      }
      if (static_cast<int>(bounds.size()) == k) {
        // Every object's residual is above the tolerance in every feasible solution.
        for (int j = 0; j < k; ++j) {
          ObjectEquilibrium& oe = result.objects[mem[j]];
          oe.residual = bounds[j];
          oe.motionless = false;
        }
        continue;
      }
      outcome = solveLp(mem, contacts, movable_set, /*certify=*/false, /*solve=*/true);
    }
    if (outcome == Outcome::kFailed) {
      result.status = EquilibriumStatus::kLpFailed;
      for (int i : mem) {
        result.objects[i].motionless = false;
        result.objects[i].residual = 1.0;
      }
      continue;
    }
    for (size_t o = 0; o < contacts.size(); ++o) result.contact_force[contacts[o]] = lp.force()[o];
    for (int j = 0; j < k; ++j) {
      ObjectEquilibrium& oe = result.objects[mem[j]];
      oe.residual = lp.residual()[j];
      oe.motionless = oe.residual <= m.options.tolerance;
    }
  }
  result.message = std::move(failures);
  return result;
}

EquilibriumResult checkEquilibrium(const Scene& scene, const std::vector<Contact>& contacts,
                                   const EquilibriumOptions& options,
                                   const EquilibriumQuery& query) {
  return EquilibriumCheck(scene, contacts, options).check(query);
}

}  // namespace cairn::reasoning
