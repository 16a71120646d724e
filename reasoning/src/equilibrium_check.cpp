#include "cairn/reasoning/equilibrium_check.h"

#include <ClpDualRowDantzig.hpp>
#include <ClpFactorization.hpp>
#include <ClpSimplex.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <numeric>
#include <string>
#include <unordered_map>

#include "cairn/core/error.h"
#include "convex_body.h"
#include "lp_certificate.h"
#include "object_index.h"

namespace cairn {
namespace {

bool fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

// One contact: its points and the edges of its friction cone (unit force directions on
// body_b), the same at every point. Built for every sampled scene, so it holds no storage of
// its own: the points are the checker's Contact's, the edges a slice of Impl::edges.
struct PreparedContact {
  int a = -1;  // object index of body_a, or -1 for the table
  int b = -1;  // object index of body_b
  const std::vector<Eigen::Vector3d>* points = nullptr;
  int edge0 = 0;  // its cone_edges edges start at Impl::edges[edge0]
};

// The optimal bases of earlier LPs (LpBasisCache), by the structure of their LP: the component's
// objects and, per contact in column order, its bodies and which of them move. A basis is kept
// by what its columns mean (a force column by its contact's bodies, cone edge and contact
// point, a slack or row logical by its row), and mapped onto a later LP with the nearest
// contact point: the point counts and orders of the contacts vary from sample to sample. An
// LP also keeps its bases under its objects alone (object_key), for LPs of the same objects
// whose contacts differ (a contact more or less, a neighbour fixed or removed). A
// mapped basis only proposes a certificate (lp_certificate.h); a poor proposal costs the
// simplex, never a wrong answer.
struct BasisItem {
  enum Kind { kForce, kSlack, kLogical } kind = kForce;
  int body_a = 0, body_b = 0;  // kForce: the contact's bodies (ids)
  int edge = 0;     // kForce: the cone edge; kSlack: 0 for s+, 1 for s-
  int row = 0;      // kSlack, kLogical
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // kForce: the contact point
};

using Basis = std::vector<BasisItem>;
// The bases of one LP structure, the most recent (or last successful) first. A basis is never
// changed once kept, so a list copied out of the cache stays valid without the lock.
using BasisList = std::vector<std::shared_ptr<const Basis>>;

// Per-thread work space of check(): the LPs are tiny and many (one analysis per Monte Carlo
// sample asks several), so their buffers are reused instead of allocated per LP.
struct Scratch {
  std::vector<char> removed, fixed, wanted, grounded, selected;  // per object of a query
  std::vector<int> parent, hops, frontier;
  std::vector<std::vector<int>> members, component_contacts;
  std::vector<int> local;
  std::vector<CoinBigIndex> start, no_entries;
  std::vector<int> index;
  std::vector<double> value, col_lb, col_ub, obj, rhs;
  std::vector<int> key, object_key, basis, contact_column, tried, columns;
  BasisList bases, object_bases;  // of key and object_key, copied out of the shared cache
  std::vector<double> force_scale, torque_scale;  // per object of the LP being built
  std::vector<double> residual, force, bounds;  // of the last decided LP; relaxation bounds
  std::vector<int> one, touching;
  detail::LpCertificate certificate;
};

// Bases by LP structure (key), not locked.
class BasisTable {
 public:
  // On test57 (m = 1000) a key rarely collects more than 16 distinct optimal bases, and the
  // 9th to 16th still decide LPs that CLP would otherwise solve (graph stage 1336 -> 1290 M
  // instructions against 8).
  static constexpr int kBasesPerKey = 16;
  static constexpr size_t kMaxEntries = 1 << 14;

  // The bases of `key`, or null.
  BasisList* find(const std::vector<int>& key) {
    const auto it = entries_.find(hash(key));
    return it != entries_.end() && it->second.key == key ? &it->second.bases : nullptr;
  }
  // A new front basis of `key` (the oldest dropped beyond kBasesPerKey).
  void push(const std::vector<int>& key, std::shared_ptr<const Basis> basis) {
    if (entries_.size() >= kMaxEntries) entries_.clear();
    Entry& e = entries_[hash(key)];
    if (e.key != key) {
      e.key = key;
      e.bases.clear();
    }
    if (static_cast<int>(e.bases.size()) == kBasesPerKey) e.bases.pop_back();
    e.bases.insert(e.bases.begin(), std::move(basis));
  }

 private:
  struct Entry {
    std::vector<int> key;
    BasisList bases;
  };
  static std::uint64_t hash(const std::vector<int>& key) {
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the 32-bit words
    for (int v : key) {
      h ^= static_cast<std::uint32_t>(v);
      h *= 1099511628211ull;
    }
    return h;
  }

  std::unordered_map<std::uint64_t, Entry> entries_;
};

// Every check first tries the bases of its own thread's table, without a lock and without
// touching the bases' reference counts (which, shared between threads, would move their cache
// lines from core to core at every LP); only when those decide nothing does it look in the
// shared cache, if it has one, for bases other threads kept.
[[gnu::noinline]] BasisTable& threadBasisTable() {
  thread_local BasisTable table;
  return table;
}

}  // namespace

class LpBasisCache {
 public:
  // The bases kept for `key` into *out (empty when there are none).
  void copy(const std::vector<int>& key, BasisList* out) {
    std::lock_guard<std::mutex> lock(mutex_);
    const BasisList* bases = table_.find(key);
    if (bases) {
      *out = *bases;
    } else {
      out->clear();
    }
  }
  void push(const std::vector<int>& key, std::shared_ptr<const Basis> basis) {
    std::lock_guard<std::mutex> lock(mutex_);
    table_.push(key, std::move(basis));
  }

 private:
  std::mutex mutex_;
  BasisTable table_;
};

std::shared_ptr<LpBasisCache> makeLpBasisCache() { return std::make_shared<LpBasisCache>(); }

namespace {

// This thread's Scratch. Out of line: references into a thread_local object that the compiler
// can see through cost a TLS address lookup at every use in the LP-building loops.
[[gnu::noinline]] Scratch& threadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

struct ObjectData {
  int id = 0;
  Eigen::Vector3d center;
  double weight = 1.0;  // N
  double length = 1.0;  // m
};

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

struct EquilibriumCheck::Impl {
  EquilibriumOptions options;
  std::vector<Contact> contacts;
  std::vector<PreparedContact> prepared;
  std::vector<Eigen::Vector3d> edges;  // the cone edges of all contacts, cone_edges each
  std::vector<ObjectData> objects;
  detail::ObjectIndex index_of;  // id -> scene index
  Eigen::Vector3d g_unit;

  // The scene index of object `id`, or -1.
  int indexOf(int id) const { return index_of.find(id); }
};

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
    ObjectData d;
    d.id = o.id;
    d.center = o.primitive.center();
    d.weight = o.primitive.volume() * options.density * g;
    d.length = std::max(detail::boundingRadius(o.primitive), 1e-6);
    if (!(std::isfinite(d.weight) && d.weight > 0.0)) {
      throw InputError("scene object " + std::to_string(o.id) + " has no positive mass");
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
    PreparedContact pc;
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
  auto active = [&](const PreparedContact& c) {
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
  // The id of the body at object index i (-1: the table).
  auto bodyId = [&m](int i) { return i < 0 ? kTableId : m.objects[i].id; };
  std::string failures;
  enum class Outcome { kUndecided, kDecided, kFailed };
  // The LP of the objects `mem` (scene indices) with the contacts `contacts` (prepared
  // indices, each touching an object of mem), in which exactly the objects with
  // is_movable(i) balance (the other bodies take any force). `certify`: try the cached bases
  // first; `solve`: then CLP. Decided: scratch.residual holds the residual per object of mem
  // and scratch.force the force per contact.
  auto solveLp = [&](const std::vector<int>& mem, const std::vector<int>& contacts,
                     auto&& is_movable, bool certify, bool solve) -> Outcome {
    const int k = static_cast<int>(mem.size());
    const int rows = 6 * k;
    std::vector<int>& key = scratch.key;
    std::vector<int>& object_key = scratch.object_key;  // the objects' bases of any contacts
    object_key.clear();
    if (reuse_bases) {
      key.clear();
      key.push_back(rows);
      key.push_back(m.options.cone_edges);
      for (int i : mem) key.push_back(m.objects[i].id);
      for (int ci : contacts) {
        const PreparedContact& c = m.prepared[ci];
        key.push_back(bodyId(c.a));
        key.push_back(bodyId(c.b));
        key.push_back((is_movable(c.a) ? 2 : 0) + (is_movable(c.b) ? 1 : 0));
      }
      object_key = {-1, m.options.cone_edges};
      for (int i : mem) object_key.push_back(m.objects[i].id);
    }
    // The bases of a key: this thread's (`mine`), then those only the shared cache has
    // (`theirs`, copied out when mine decide nothing).
    BasisTable& table = threadBasisTable();
    LpBasisCache* const shared = m.options.basis_cache.get();
    auto copyTheirs = [&](const std::vector<int>& of, const BasisList* mine, BasisList* theirs) {
      theirs->clear();
      if (!shared) return;
      shared->copy(of, theirs);
      if (!mine) return;
      theirs->erase(std::remove_if(theirs->begin(), theirs->end(),
                                   [&](const auto& b) {
                                     return std::find(mine->begin(), mine->end(), b) != mine->end();
                                   }),
                    theirs->end());
    };
    // Certify only, and no basis of these objects kept: nothing to try (the LP is not built).
    if (!solve) {
      if (!(reuse_bases && certify)) return Outcome::kUndecided;
      auto any = [&](const std::vector<int>& of) {
        const BasisList* mine = table.find(of);
        if (mine && !mine->empty()) return true;
        copyTheirs(of, mine, &scratch.bases);
        return !scratch.bases.empty();
      };
      if (!any(key) && !any(object_key)) return Outcome::kUndecided;
    }
    // Build the LP (column-major).
    std::vector<int>& local = scratch.local;  // scene index -> index in the component
    local.resize(n);
    double w_ref = 0.0;
    for (int j = 0; j < k; ++j) {
      local[mem[j]] = j;
      w_ref += m.objects[mem[j]].weight;
    }
    w_ref /= k;
    std::vector<CoinBigIndex>& start = scratch.start;
    std::vector<int>& index = scratch.index;
    std::vector<double>& value = scratch.value;
    // Entries written through a running count into buffers sized for the most there can be
    // (12 per force column, 1 per slack column); the buffers only grow.
    size_t max_entries = 2 * static_cast<size_t>(rows);
    size_t max_columns = 2 * static_cast<size_t>(rows);
    for (int ci : contacts) {
      const PreparedContact& c = m.prepared[ci];
      max_entries += 12 * c.points->size() * static_cast<size_t>(m.options.cone_edges);
      max_columns += c.points->size() * static_cast<size_t>(m.options.cone_edges);
    }
    if (index.size() < max_entries) {
      index.resize(max_entries);
      value.resize(max_entries);
    }
    if (start.size() < max_columns + 1) start.resize(max_columns + 1);
    size_t nz = 0;
    int col_count = 0;
    start[0] = 0;
    // Per object of the component: the scales of its force and torque rows (the same
    // quotients for each of its columns, so computed once).
    std::vector<double>& force_scale = scratch.force_scale;
    std::vector<double>& torque_scale = scratch.torque_scale;
    force_scale.resize(k);
    torque_scale.resize(k);
    for (int j = 0; j < k; ++j) {
      const ObjectData& o = m.objects[mem[j]];
      force_scale[j] = w_ref / o.weight;
      torque_scale[j] = w_ref / (o.weight * o.length);
    }
    // The entries of one force column on object obj: cone edge e at the point whose offset
    // from obj's centre is d.
    auto addEntries = [&](int obj, double sign, const Eigen::Vector3d& d,
                          const Eigen::Vector3d& e) {
      const int j = local[obj];
      const int r0 = 6 * j;
      const Eigen::Vector3d f = sign * e * force_scale[j];
      const Eigen::Vector3d t = sign * d.cross(e) * torque_scale[j];
      // Explicit zeros are left out (CLP expects none).
      for (int r = 0; r < 3; ++r) {
        if (f[r] != 0.0) {
          index[nz] = r0 + r;
          value[nz++] = f[r];
        }
      }
      for (int r = 0; r < 3; ++r) {
        if (t[r] != 0.0) {
          index[nz] = r0 + 3 + r;
          value[nz++] = t[r];
        }
      }
    };
    for (int ci : contacts) {
      const PreparedContact& c = m.prepared[ci];
      const bool move_b = is_movable(c.b), move_a = is_movable(c.a);
      const Eigen::Vector3d* edges = m.edges.data() + c.edge0;
      for (const auto& p : *c.points) {
        const Eigen::Vector3d d_b = move_b ? Eigen::Vector3d(p - m.objects[c.b].center) : p;
        const Eigen::Vector3d d_a = move_a ? Eigen::Vector3d(p - m.objects[c.a].center) : p;
        for (int j = 0; j < m.options.cone_edges; ++j) {
          const Eigen::Vector3d& e = edges[j];
          if (move_b) addEntries(c.b, 1.0, d_b, e);
          if (move_a) addEntries(c.a, -1.0, d_a, e);
          start[++col_count] = static_cast<CoinBigIndex>(nz);
        }
      }
    }
    const int force_columns = col_count;
    for (int r = 0; r < rows; ++r) {
      for (double sign : {1.0, -1.0}) {
        index[nz] = r;
        value[nz++] = sign;
        start[++col_count] = static_cast<CoinBigIndex>(nz);
      }
    }
    const int cols = col_count;
    std::vector<double>& rhs = scratch.rhs;
    rhs.assign(rows, 0.0);
    for (int j = 0; j < k; ++j) {
      for (int r = 0; r < 3; ++r) rhs[6 * j + r] = -m.g_unit[r];
    }
    // The stored solution of a decided LP: contact forces and per-object residuals.
    auto storeForces = [&](const double* x) {
      std::vector<double>& out = scratch.force;
      out.clear();
      int col = 0;
      for (int ci : contacts) {
        const PreparedContact& c = m.prepared[ci];
        double force = 0.0;
        for (size_t e = 0; e < c.points->size() * static_cast<size_t>(m.options.cone_edges); ++e) {
          force += std::max(0.0, x[col++]);
        }
        out.push_back(force * w_ref);
      }
    };
    // Column layout: contact ordinal o starts at contact_column[o]; point p, edge e at
    // contact_column[o] + p * cone_edges + e; then s+ / s- of row r at force_columns + 2 r (+1).
    const int edges_per_point = m.options.cone_edges;
    std::vector<int>& contact_column = scratch.contact_column;
    contact_column.clear();
    {
      int col = 0;
      for (int ci : contacts) {
        contact_column.push_back(col);
        col += static_cast<int>(m.prepared[ci].points->size()) * edges_per_point;
      }
    }
    auto mapBasis = [&](const std::vector<BasisItem>& items) {
      std::vector<int>& out = scratch.basis;
      out.clear();
      for (const BasisItem& it : items) {
        int col = -1;
        if (it.kind == BasisItem::kLogical) {
          col = cols + it.row;
        } else if (it.kind == BasisItem::kSlack) {
          col = force_columns + 2 * it.row + it.edge;
        } else {
          int o = 0;  // the contact of the item's bodies
          const int n_contacts = static_cast<int>(contacts.size());
          while (o < n_contacts && !(bodyId(m.prepared[contacts[o]].a) == it.body_a &&
                                     bodyId(m.prepared[contacts[o]].b) == it.body_b)) {
            ++o;
          }
          if (o == n_contacts) return false;
          const auto& pts = *m.prepared[contacts[o]].points;
          int best = -1;
          double best_d = 1e300;
          for (int p = 0; p < static_cast<int>(pts.size()); ++p) {
            const double d = (pts[p] - it.point).squaredNorm();
            if (d < best_d) {
              best_d = d;
              best = p;
            }
          }
          if (best < 0) return false;
          col = contact_column[o] + best * edges_per_point + it.edge;
        }
        if (std::find(out.begin(), out.end(), col) != out.end()) return false;
        out.push_back(col);
      }
      return static_cast<int>(out.size()) == rows;
    };
    auto keepBasis = [&](const std::vector<int>& basis, Basis* items) {
      items->clear();
      if (static_cast<int>(basis.size()) != rows) return;
      for (int col : basis) {
        BasisItem it;
        if (col >= cols) {
          it.kind = BasisItem::kLogical;
          it.row = col - cols;
        } else if (col >= force_columns) {
          it.kind = BasisItem::kSlack;
          it.row = (col - force_columns) / 2;
          it.edge = (col - force_columns) % 2;
        } else {
          const int o = static_cast<int>(
              std::upper_bound(contact_column.begin(), contact_column.end(), col) -
              contact_column.begin() - 1);
          const int within = col - contact_column[o];
          it.body_a = bodyId(m.prepared[contacts[o]].a);
          it.body_b = bodyId(m.prepared[contacts[o]].b);
          it.edge = within % edges_per_point;
          it.point = (*m.prepared[contacts[o]].points)[within / edges_per_point];
        }
        items->push_back(it);
      }
    };
    bool warm = false;  // scratch.basis: CLP's start (see below)
    if (reuse_bases && certify) {
      detail::ComponentLp lp;
      lp.rows = rows;
      lp.cols = cols;
      lp.force_columns = force_columns;
      lp.start = start.data();
      lp.index = index.data();
      lp.value = value.data();
      lp.rhs = rhs.data();
      detail::LpCertificate& cert = scratch.certificate;
      cert.verdict = detail::LpVerdict::kUndecided;
      // The column sets tried on this LP, sorted, one after another (bases kept for other
      // samples often map onto the same columns: their certificates would be the same).
      std::vector<int>& tried = scratch.tried;
      tried.clear();
      auto triedBefore = [&] {
        std::vector<int>& columns = scratch.columns;
        columns.assign(scratch.basis.begin(), scratch.basis.end());
        std::sort(columns.begin(), columns.end());
        const auto size = static_cast<std::ptrdiff_t>(columns.size());
        for (auto at = tried.begin(); at != tried.end(); at += size) {
          if (std::equal(columns.begin(), columns.end(), at)) return true;
        }
        tried.insert(tried.end(), columns.begin(), columns.end());
        return false;
      };
      // The first of `bases` that decides the LP, or -1.
      auto decide = [&](const BasisList& bases) -> int {
        for (size_t t = 0; t < bases.size(); ++t) {
          if (!mapBasis(*bases[t]) || triedBefore()) continue;
          detail::certifyFromBasis(lp, scratch.basis, m.options.tolerance, &cert);
          if (cert.verdict != detail::LpVerdict::kUndecided) return static_cast<int>(t);
        }
        return -1;
      };
      // Tries the bases of `of` (this thread's, then the shared cache's others; one of those
      // that decides becomes this thread's too); *mine and *theirs: the lists tried.
      auto decideWith = [&](const std::vector<int>& of, BasisList** mine, BasisList* theirs) {
        *mine = table.find(of);
        theirs->clear();
        const int t = *mine ? decide(**mine) : -1;
        if (t >= 0) {
          // Tried first next time.
          std::rotate((*mine)->begin(), (*mine)->begin() + t, (*mine)->begin() + t + 1);
          return;
        }
        copyTheirs(of, *mine, theirs);
        const int u = decide(*theirs);
        if (u >= 0) table.push(of, (*theirs)[static_cast<size_t>(u)]);
      };
      BasisList *mine = nullptr, *object_mine = nullptr;
      BasisList& theirs = scratch.bases;
      BasisList& object_theirs = scratch.object_bases;
      object_theirs.clear();
      decideWith(key, &mine, &theirs);
      // Nothing decided: the bases of the same objects from LPs with other contacts.
      if (cert.verdict == detail::LpVerdict::kUndecided) {
        decideWith(object_key, &object_mine, &object_theirs);
      }
      if (cert.verdict != detail::LpVerdict::kUndecided) {
        ++result.lp_solved;
        ++result.lp_certified;
        storeForces(cert.force.data());
        scratch.residual.assign(cert.residual.begin(), cert.residual.begin() + k);
        return Outcome::kDecided;
      }
      // CLP's start (one object): the first basis of these lists that maps onto this LP.
      if (k == 1) {
        const BasisList* const lists[] = {mine, &theirs, object_mine, &object_theirs};
        for (const BasisList* list : lists) {
          if (list && !list->empty() && mapBasis(*list->front())) {
            warm = true;
            break;
          }
        }
      }
    }
    if (!solve) return Outcome::kUndecided;
    std::vector<double>& col_lb = scratch.col_lb;
    std::vector<double>& col_ub = scratch.col_ub;
    std::vector<double>& obj = scratch.obj;
    col_lb.assign(cols, 0.0);
    col_ub.assign(cols, COIN_DBL_MAX);
    obj.assign(cols, 0.0);
    for (int c = force_columns; c < cols; ++c) obj[c] = 1.0;
    // One solver object per thread: constructing a ClpSimplex (its message tables) costs more
    // than solving these small LPs. Rows are already normalized by weight, so CLP's scaling is
    // off (it also avoids optima of the scaled problem that are not optimal unscaled).
    thread_local ClpSimplex model = [] {
      ClpSimplex m;
      m.setLogLevel(0);
      m.messageHandler()->setLogLevel(0);
      return m;
    }();
    thread_local const int default_iterations = model.maximumIterations();
    // The bounds, costs and rows are loaded with an empty matrix, and the matrix handed over
    // (CLP owns it): loading it directly copies it twice (into a CoinPackedMatrix, then into
    // CLP's own).
    std::vector<CoinBigIndex>& no_entries = scratch.no_entries;
    no_entries.assign(static_cast<size_t>(cols) + 1, 0);
    model.loadProblem(cols, rows, no_entries.data(), index.data(), value.data(), col_lb.data(),
                      col_ub.data(), obj.data(), rhs.data(), rhs.data());
    model.replaceMatrix(new CoinPackedMatrix(true, rows, cols, static_cast<CoinBigIndex>(nz),
                                             value.data(), index.data(), start.data(), nullptr),
                        /*deleteCurrent=*/true);
    model.setMaximumIterations(m.options.max_iterations > 0 ? m.options.max_iterations
                                                            : default_iterations);
    model.scaling(0);
    // For these tiny LPs the simple factorization and Dantzig pricing are about 40 % faster
    // than CLP's defaults (measured on mOSD samples).
    model.factorization()->forceOtherFactorization(2);
    ClpDualRowDantzig dantzig;
    model.setDualRowPivotAlgorithm(dantzig);
    if (warm) {
      model.createStatus();
      for (int c = 0; c < cols; ++c) model.setColumnStatus(c, ClpSimplex::atLowerBound);
      for (int r = 0; r < rows; ++r) model.setRowStatus(r, ClpSimplex::atLowerBound);
      for (int b : scratch.basis) {
        if (b < cols) {
          model.setColumnStatus(b, ClpSimplex::basic);
        } else {
          model.setRowStatus(b - cols, ClpSimplex::basic);
        }
      }
    }
    // Dual simplex from the all-slack basis (dual feasible: costs >= 0); primal if it did not
    // end at a proven optimum.
    model.dual();
    if (model.status() != 0 || model.secondaryStatus() != 0) model.primal();
    ++result.lp_solved;
    const bool optimal = model.status() == 0 && model.secondaryStatus() == 0;
    const double* x = model.getColSolution();
    if (!optimal || x == nullptr) {
      failures += "CLP status " + std::to_string(model.status()) + "/" +
                  std::to_string(model.secondaryStatus()) + " for the component of object " +
                  std::to_string(m.objects[mem[0]].id) + "; ";
      return Outcome::kFailed;
    }
    storeForces(x);
    if (reuse_bases) {
      detail::basisOf(model, rows, cols, &scratch.basis);
      auto kept = std::make_shared<Basis>();
      keepBasis(scratch.basis, kept.get());
      if (shared) shared->push(key, kept);
      if (!object_key.empty()) {
        if (shared) shared->push(object_key, kept);
        table.push(object_key, kept);
      }
      table.push(key, std::move(kept));
    }
    scratch.residual.assign(k, 0.0);
    for (int j = 0; j < k; ++j) {
      double residual = 0.0;
      for (int r = 0; r < 6; ++r) {
        const int c = force_columns + 2 * (6 * j + r);
        residual += std::max(0.0, x[c]) + std::max(0.0, x[c + 1]);
      }
      scratch.residual[j] = residual;
    }
    return Outcome::kDecided;
  };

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
    Outcome outcome = solveLp(mem, contacts, movable, reuse_bases, !relax);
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
            solveLp(one, touching, [j](int i) { return i == j; }, /*certify=*/true, /*solve=*/true);
        if (o != Outcome::kDecided || !(scratch.residual[0] > m.options.tolerance + kClpSlack)) {
          failures.resize(failures_before);  // a relaxation is no LP of the query
          break;
        }
        bounds.push_back(scratch.residual[0]);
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
      outcome = solveLp(mem, contacts, movable, /*certify=*/false, /*solve=*/true);
    }
    if (outcome == Outcome::kFailed) {
      result.status = EquilibriumStatus::kLpFailed;
      for (int i : mem) {
        result.objects[i].motionless = false;
        result.objects[i].residual = 1.0;
      }
      continue;
    }
    for (size_t o = 0; o < contacts.size(); ++o) result.contact_force[contacts[o]] = scratch.force[o];
    for (int j = 0; j < k; ++j) {
      ObjectEquilibrium& oe = result.objects[mem[j]];
      oe.residual = scratch.residual[j];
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

}  // namespace cairn
