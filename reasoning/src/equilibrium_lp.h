#pragma once
// The LP of one component of an equilibrium query (EquilibriumCheck::check,
// cairn/reasoning/equilibrium_check.h): the contact forces that balance the component's
// movable objects with the least residual, decided by a certificate from an earlier optimal
// basis (lp_certificate.h) or by CLP. EquilibriumLp owns the LP's work space (its buffers are
// reused from LP to LP: one analysis per Monte Carlo sample asks several tiny LPs); use one per
// thread (threadEquilibriumLp()). Internal to cairn_reasoning; CLP stays in the .cpp.

#include <Eigen/Core>
#include <CoinTypes.hpp>
#include <memory>
#include <string>
#include <vector>

#include "cairn/reasoning/contact.h"
#include "cairn/reasoning/equilibrium_check.h"
#include "lp_certificate.h"
#include "object_index.h"

namespace cairn::reasoning::detail {

// One contact: its points and the edges of its friction cone (unit force directions on
// body_b), the same at every point. Built for every sampled scene, so it holds no storage of
// its own: the points are the checker's Contact's, the edges a slice of EquilibriumData::edges.
struct PreparedContact {
  int a = -1;  // object index of body_a, or -1 for the table
  int b = -1;  // object index of body_b
  const std::vector<Eigen::Vector3d>* points = nullptr;
  int edge0 = 0;  // its cone_edges edges start at EquilibriumData::edges[edge0]
};

// An object of the checked scene, as the LPs see it.
struct ObjectData {
  int id = 0;
  Eigen::Vector3d center;
  double weight = 1.0;  // N
  double length = 1.0;  // m
};

// What an EquilibriumCheck prepares once per scene and its LPs read.
struct EquilibriumData {
  EquilibriumOptions options;
  std::vector<Contact> contacts;
  std::vector<PreparedContact> prepared;
  std::vector<Eigen::Vector3d> edges;  // the cone edges of all contacts, cone_edges each
  std::vector<ObjectData> objects;
  ObjectIndex index_of;  // id -> scene index
  Eigen::Vector3d g_unit;

  // The scene index of object `id`, or -1.
  int indexOf(int id) const { return index_of.find(id); }
};

// Which bodies balance in an LP (the others take any force): by object index, -1 being the
// table, which never does. Either the objects neither removed nor fixed by the query, or the
// one object `only` (a single-object relaxation).
struct MovableSet {
  const std::vector<char>* removed = nullptr;
  const std::vector<char>* fixed = nullptr;
  int only = -1;
  bool operator()(int i) const {
    if (only >= 0) return i == only;
    return i >= 0 && !(*removed)[i] && !(*fixed)[i];
  }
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

enum class LpOutcome { kUndecided, kDecided, kFailed };

class EquilibriumLp {
 public:
  // The LP of the objects `mem` (scene indices) with the contacts `contacts` (prepared
  // indices, each touching an object of mem), in which exactly the objects of `is_movable`
  // balance. `reuse_bases`: certificates from kept bases are allowed (and CLP's optimal bases
  // kept); `certify`: try the kept bases first; `solve`: then CLP. Counts the LPs decided in
  // result->lp_solved and lp_certified; a CLP failure is appended to *failures. Decided:
  // residual() holds the residual per object of mem and force() the force per contact (N).
  LpOutcome solve(const EquilibriumData& m, const std::vector<int>& mem,
                  const std::vector<int>& contacts, const MovableSet& is_movable,
                  bool reuse_bases, bool certify, bool solve, EquilibriumResult* result,
                  std::string* failures);

  const std::vector<double>& residual() const { return scratch_.residual; }
  const std::vector<double>& force() const { return scratch_.force; }

 private:
  struct Scratch {
    std::vector<int> local;
    std::vector<CoinBigIndex> start, no_entries;
    std::vector<int> index;
    std::vector<double> value, col_lb, col_ub, obj, rhs;
    std::vector<int> key, object_key, basis, contact_column, tried, columns;
    BasisList bases, object_bases;  // of key and object_key, copied out of the shared cache
    std::vector<double> force_scale, torque_scale;  // per object of the LP being built
    std::vector<double> residual, force;  // of the last decided LP
    LpCertificate certificate;
  };
  Scratch scratch_;
};

// This thread's EquilibriumLp.
EquilibriumLp& threadEquilibriumLp();

}  // namespace cairn::reasoning::detail
