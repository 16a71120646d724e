#pragma once
/// @file
/// Static equilibrium of the objects of a concrete scene under gravity (Mojtahedzadeh et al.
/// 2015, "Support relation analysis and decision making for safe robotic manipulation tasks").
///
/// The linear program: at every contact point a non-negative force magnitude along each edge of
/// a linearized Coulomb friction cone (friction coefficient mu, `cone_edges` edges, the cone
/// around the contact normal; the force on body_b is along the edges, the force on body_a is its
/// opposite). For every movable object i, with weight W_i = m_i |g| (m_i = volume · density) and
/// length L_i (its bounding radius, the largest distance from its centre to its surface):
///     sum of contact forces on i / W_i          + s⁺ − s⁻ = −g / |g|      (3 rows)
///     sum of contact torques about c_i / (W_i L_i) + s⁺ − s⁻ = 0         (3 rows)
/// with slack s⁺, s⁻ >= 0 (12 per object), minimizing the total slack. Gravity acts at the
/// centre c_i and has no torque about it. The residual of object i is the sum of its 12 slacks
/// (dimensionless: 1 means its whole weight is unbalanced); it is motionless iff the residual is
/// at most `tolerance`.
///
/// Fixed bodies (the table, and objects listed as fixed, e.g. braced by a hand) take any
/// force. Removed objects and their contacts are left out. The LP is solved per connected
/// component of the movable objects (contacts between movable objects connect them); a
/// component that touches no fixed body cannot be motionless under gravity and is reported so
/// without an LP. The solver is COIN-OR CLP.

#include <memory>
#include <string>
#include <vector>

#include "cairn/core/scene.h"
#include "cairn/reasoning/contact.h"

namespace cairn::reasoning {

/// The optimal LP bases that EquilibriumOptions::reuse_bases keeps, by LP structure, for the
/// checks that share it (from any thread: access is locked). Opaque; bounded in size.
class LpBasisCache;
/// A new, empty cache.
std::shared_ptr<LpBasisCache> makeLpBasisCache();

/// Options of the equilibrium check.
struct EquilibriumOptions {
  double friction = 0.5;             ///< Coulomb friction coefficient mu (>= 0), every contact
  int cone_edges = 4;                ///< edges of each linearized friction cone (>= 4)
  double density = kDefaultDensity;  ///< kg/m^3, uniform (masses = volume · density)
  double tolerance = 1e-3;           ///< residual (fraction of the weight) below which an object is
                                     ///< motionless
  /// Iteration limit of each LP (CLP's maximum number of iterations, for the dual simplex and
  /// the primal one that follows it when the dual did not end at an optimum); 0: CLP's default
  /// (effectively none: these LPs need a few tens at most). A small limit (1) makes every LP
  /// stop before its optimum, i.e. status kLpFailed: meant for tests of that path.
  int max_iterations = 0;
  /// Decide an LP without the simplex when one of the last optimal bases of earlier LPs (of
  /// the same structure, i.e. component objects and contacts, then of the same objects with
  /// other contacts; kept per thread and in basis_cache, mapped onto the new contacts and
  /// points) proves its answer: a force solution leaving at most tolerance / 2 of slack (all
  /// motionless), or an optimal basis (for more than one object, the unique one) whose
  /// residuals are clear of the tolerance. The decisions are CLP's (the certificates are
  /// checked on the LP's own coefficients); the residuals and contact forces are those of the
  /// certified solution. An LP of one object that no basis decides starts CLP's dual simplex
  /// from the first basis that maps onto it (its optimum, the residual, is unique). Off when
  /// max_iterations > 0.
  bool reuse_bases = true;
  /// Only the motionless verdicts are wanted (with reuse_bases): a component of several
  /// objects whose LP no cached basis decides is first bounded object by object. The LP of
  /// object i alone, the other objects of its component held fixed (taking any force), is a
  /// relaxation: every solution of the component's LP gives one of it with the same residual
  /// of i, so its optimum bounds i's residual from below in every solution, CLP's included.
  /// When every object's bound exceeds the tolerance by more than CLP's accuracy (1e-5), all
  /// are reported not motionless, with the bounds as residuals (CLP's residuals of such a
  /// component are one optimum among many, so they are not reproduced), and the contact
  /// forces of the component are not set (-1). The relaxations are decided like other LPs
  /// (cached bases, else CLP). Otherwise the component's LP goes to CLP as usual.
  bool verdicts_only = false;
  /// Where reuse_bases keeps and finds its bases: this cache, shared by every check that holds
  /// it (e.g. the analyses of one support graph's samples, on all its threads), or, when null,
  /// a cache of the calling thread. The verdicts do not depend on it (see reuse_bases).
  std::shared_ptr<LpBasisCache> basis_cache;

  /// True if every field is usable; otherwise false with the reason in *why (if not null).
  bool isValid(std::string* why) const;
};

/// Which variant of the scene to check.
struct EquilibriumQuery {
  std::vector<int> removed;  ///< objects taken out of the scene with all their contacts
  std::vector<int> fixed;    ///< objects held fixed (braced) like the table
  /// If not empty: only the components containing these objects are evaluated; all other
  /// objects are reported with `evaluated == false`.
  std::vector<int> only;
  /// With `only`: if >= 0, a local check in which objects more than this many contact hops
  /// (through contacts between movable objects) from the `only` objects are held fixed, like
  /// the table. Cheaper on large components; exact when those objects would be motionless
  /// anyway. -1: whole components (exact).
  int neighborhood = -1;
};

/// The outcome for one object.
struct ObjectEquilibrium {
  int id = 0;
  bool evaluated = false;   ///< false: removed, fixed, or outside `only`
  bool motionless = false;  ///< residual <= tolerance (fixed objects count as motionless)
  double residual = 0.0;    ///< sum of the object's slacks, fraction of its weight
  bool grounded = false;    ///< its component touches a fixed body
  /// The component it was evaluated in (objects solved in one LP share it; a scene index, not
  /// an id); -1 when not evaluated.
  int component = -1;
};

/// Whether the LPs could be solved.
enum class EquilibriumStatus {
  kOk,        ///< every LP solved to optimality
  kLpFailed,  ///< CLP did not reach an optimum for some component (see message); those
              ///< objects are reported not motionless
};

/// The result of one check.
struct EquilibriumResult {
  EquilibriumStatus status = EquilibriumStatus::kOk;
  std::string message;                     ///< details when status != kOk
  std::vector<ObjectEquilibrium> objects;  ///< one per scene object, in scene order
  /// Per contact of the checker (EquilibriumCheck::contacts() order): the total force it
  /// carries in the optimal LP solution of its component, N (the sum of its cone-edge force
  /// magnitudes); -1 when the contact is in no component solved to optimality (removed,
  /// between fixed bodies, outside `only`, ungrounded, or LP failed).
  std::vector<double> contact_force;
  int lp_solved = 0;                       ///< number of LPs solved (for benchmarks)
  int lp_certified = 0;  ///< of those, decided by a certificate without CLP (reuse_bases)

  bool ok() const { return status == EquilibriumStatus::kOk; }
  /// The entry of object `id`, or nullptr.
  const ObjectEquilibrium* find(int id) const;
  /// Whether object `id` was evaluated and is motionless.
  bool motionless(int id) const;
};

/// The equilibrium checker of one scene with its contacts; answers several queries (the
/// support analysis asks one per removed object). Thread-compatible: const methods may be
/// called concurrently.
class EquilibriumCheck {
 public:
  /// @throws InputError if the options are invalid or the scene's gravity is zero / not finite,
  ///         an object's centre or a contact's normal or point is not finite, or a contact
  ///         names an unknown body.
  EquilibriumCheck(const Scene& scene, std::vector<Contact> contacts,
                   const EquilibriumOptions& options = {});
  ~EquilibriumCheck();
  EquilibriumCheck(EquilibriumCheck&&) noexcept;
  EquilibriumCheck& operator=(EquilibriumCheck&&) noexcept;

  /// Solves the query. Unknown ids in the query are ignored. Never throws on LP failure (see
  /// EquilibriumResult::status).
  EquilibriumResult check(const EquilibriumQuery& query = {}) const;

  const std::vector<Contact>& contacts() const;
  /// Moves the contacts out (for a caller that keeps them after its last check); the checker
  /// is left without contacts and must not be asked again.
  std::vector<Contact> releaseContacts() &&;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Convenience: one check of `scene` with `contacts`.
EquilibriumResult checkEquilibrium(const Scene& scene, const std::vector<Contact>& contacts,
                                   const EquilibriumOptions& options = {},
                                   const EquilibriumQuery& query = {});

}  // namespace cairn::reasoning
