#include "equilibrium_lp.h"

#include <ClpDualRowDantzig.hpp>
#include <ClpFactorization.hpp>
#include <ClpSimplex.hpp>
#include <algorithm>
#include <cstdint>
#include <mutex>
#include <unordered_map>

#include "lp_start_guard.h"

namespace cairn::reasoning {
namespace detail {
namespace {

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
}  // namespace detail

class LpBasisCache {
 public:
  // The bases kept for `key` into *out (empty when there are none).
  void copy(const std::vector<int>& key, detail::BasisList* out) {
    std::lock_guard<std::mutex> lock(mutex_);
    const detail::BasisList* bases = table_.find(key);
    if (bases) {
      *out = *bases;
    } else {
      out->clear();
    }
  }
  void push(const std::vector<int>& key, std::shared_ptr<const detail::Basis> basis) {
    std::lock_guard<std::mutex> lock(mutex_);
    table_.push(key, std::move(basis));
  }

 private:
  std::mutex mutex_;
  detail::BasisTable table_;
};

std::shared_ptr<LpBasisCache> makeLpBasisCache() { return std::make_shared<LpBasisCache>(); }

namespace detail {

EquilibriumLp& threadEquilibriumLp() {
  thread_local EquilibriumLp lp;
  return lp;
}

LpOutcome EquilibriumLp::solve(const EquilibriumData& m, const std::vector<int>& mem,
                               const std::vector<int>& contacts, const MovableSet& is_movable,
                               bool reuse_bases, bool certify, bool solve,
                               EquilibriumResult* result, std::string* failures) {
  using Outcome = LpOutcome;
  Scratch& scratch = scratch_;
  const int n = static_cast<int>(m.objects.size());
  // The id of the body at object index i (-1: the table).
  auto bodyId = [&m](int i) { return i < 0 ? kTableId : m.objects[i].id; };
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
  detail::ComponentLp lp;
  lp.rows = rows;
  lp.cols = cols;
  lp.force_columns = force_columns;
  lp.start = start.data();
  lp.index = index.data();
  lp.value = value.data();
  lp.rhs = rhs.data();
  bool warm = false;  // scratch.basis: CLP's start (see below)
  if (reuse_bases && certify) {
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
      ++result->lp_solved;
      ++result->lp_certified;
      storeForces(cert.force.data());
      scratch.residual.assign(cert.residual.begin(), cert.residual.begin() + k);
      return Outcome::kDecided;
    }
    // CLP's start (one object): the first basis of these lists that maps onto this LP and is
    // well conditioned there (a numerically singular start makes CLP abort: lp_start_guard.h).
    if (k == 1) {
      const BasisList* const lists[] = {mine, &theirs, object_mine, &object_theirs};
      for (const BasisList* list : lists) {
        if (list && !list->empty() && mapBasis(*list->front()) &&
            wellConditionedStart(lp, scratch.basis)) {
          warm = true;
          break;
        }
      }
    }
  }
  if (!solve) return Outcome::kUndecided;
  if (!finiteLp(lp, static_cast<CoinBigIndex>(nz))) {
    *failures += "the LP of the component of object " + std::to_string(m.objects[mem[0]].id) +
                 " has a coefficient that is not finite (not given to CLP); ";
    return Outcome::kFailed;
  }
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
  ++result->lp_solved;
  const bool optimal = model.status() == 0 && model.secondaryStatus() == 0;
  const double* x = model.getColSolution();
  if (!optimal || x == nullptr) {
    *failures += "CLP status " + std::to_string(model.status()) + "/" +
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
}

}  // namespace detail
}  // namespace cairn::reasoning
