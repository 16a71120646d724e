#pragma once
/// @file
/// Deterministic support analysis of one concrete scene: which body directly supports which.
///
/// SUPP(A, B) ("A supports B") for A in objects ∪ {table}, B a movable object:
///
/// **kStaticEquilibrium ("steq", Mojtahedzadeh et al. 2015).** SUPP(A, B) holds iff A touches
/// B, B is motionless in the scene, and B is not motionless once A and all its contacts are
/// removed (EquilibriumCheck with `removed = {A}`).
///
/// **kSupportPolygon ("steq-sp", Kartmann et al. 2018).** Geometry proposes, equilibrium
/// decides where geometry cannot:
///  1. bottom-up: a contact whose normal is within `bottom_up_angle` of the upward direction
///     (−gravity) makes its lower body a bottom-up supporter of its upper body: edge (lower,
///     upper). These edges are kept as they are (with `verify_bottom_up`, they must also pass
///     the steq removal test);
///  2. support polygon of B: the convex hull of the points of B's bottom-up contacts, projected
///     along gravity. If B's centre of mass is not inside it by at least `polygon_margin` (or
///     B has no bottom-up contact), every other body touching B (from above or the side) is a
///     top-down candidate;
///  3. a top-down candidate A becomes an edge (A, B) iff the steq test holds: B is motionless
///     in the scene and not motionless once A is removed (checked locally, see
///     `neighborhood`). In a local removal test, what rests on B (its load: the bodies above B's
///     bottom-up contacts, transitively) moves with its weight when B and its load are
///     motionless in a local check in which the load moves; a load held fixed would hold B like
///     a clamp (a counterweight's removal would never let its board tip while another box lies
///     on the board). Where the load's fitted weights cannot explain that B stands, the removal
///     test holds it fixed, as the scene's check does.
/// So the LP is solved only for objects whose centre of mass lies outside their support
/// polygon (and for `report_motionless`).
///
/// Both methods treat objects listed in `fixed` (braced) like the table: they take any force and
/// need no support. Objects without any contact are reported floating; movable objects without a
/// supporter are reported unsupported (with a warning).

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cairn/core/primitive.h"
#include "cairn/core/scene.h"
#include "cairn/reasoning/contact.h"
#include "cairn/reasoning/contact_detector.h"
#include "cairn/reasoning/equilibrium_check.h"

namespace cairn::reasoning {
using cairn::toString;  // core's overloads stay visible beside this library's

/// The deterministic methods (see the file comment).
enum class SupportMethod {
  kStaticEquilibrium,  ///< "steq"
  kSupportPolygon,     ///< "steq-sp"
};
/// "steq" or "steq-sp".
const char* toString(SupportMethod method);
/// Inverse of toString; nullopt for an unknown name.
std::optional<SupportMethod> supportMethodFromString(std::string_view name);

/// Options of analyzeSupport. Angles in radians, lengths in metres.
struct SupportAnalysisOptions {
  SupportMethod method = SupportMethod::kSupportPolygon;
  ContactOptions contact;
  EquilibriumOptions equilibrium;
  /// steq-sp: a contact is bottom-up when its normal is within this angle of −gravity.
  double bottom_up_angle = 45.0 * 3.14159265358979323846 / 180.0;
  /// steq-sp: the centre of mass must lie this far inside the support polygon, else top-down
  /// candidates are checked.
  double polygon_margin = 0.002;
  /// steq-sp: bottom-up edges must also pass the steq removal test.
  bool verify_bottom_up = false;
  /// steq-sp: the equilibrium checks of step 3 are local: objects more than this many contact
  /// hops from the checked object B are held fixed (EquilibriumQuery::neighborhood); -1 solves
  /// whole components. With 0 only B moves: the bodies touching it push as hard as needed
  /// (like the support polygon test, a top-down supporter counts whatever its weight), and the
  /// LPs stay tiny in large clusters of touching objects; with 1 B's neighbours move too (their
  /// weights count). On mOSD both give the same F1 within one edge; 0 is 2-3x faster. The
  /// removal tests of a B whose load stands with its weights move the load too (step 3 above;
  /// one more local LP per analysis with such a B). steq always solves whole components.
  int neighborhood = 0;
  /// steq-sp: also solve the full-scene LP for every object so that ObjectSupport::motionless
  /// is known for all (steq always does). The probabilistic graph turns this off.
  bool report_motionless = true;
  /// Decide for every movable object whether it is at rest (ObjectSupport::at_rest,
  /// cairn/reasoning/standing.h): steq-sp then also checks the equilibrium of the objects whose
  /// centre of mass lies outside their support polygon and that have no top-down candidate
  /// (steq knows every object's equilibrium anyway). The standing-scene graph turns this on.
  bool check_rest = false;
  /// With check_rest: decide only whether each object is at rest and find no edges
  /// (SupportRelation::edges empty; no removal tests). The at-rest verdicts are those of the
  /// full analysis (the same equilibrium checks), at a fraction of its cost: the standing-scene
  /// graph's draws and redraw rounds need only the verdicts until a draw stands. No warnings;
  /// ObjectSupport::unsupported is not decided (false).
  bool rest_only = false;
  /// Objects held fixed (braced): treated like the table.
  std::vector<int> fixed;

  /// True if every field is usable; otherwise false with the reason in *why (if not null).
  bool isValid(std::string* why) const;
};

/// One support edge.
struct SupportEdge {
  enum class Kind {
    kRemoval,   ///< steq: removal test
    kBottomUp,  ///< steq-sp: bottom-up contact
    kTopDown,   ///< steq-sp: top-down candidate confirmed by the removal test
  };
  int supporter = kTableId;  ///< A: kTableId or an object id
  int supported = 2;         ///< B: an object id
  Kind kind = Kind::kRemoval;

  bool operator<(const SupportEdge& o) const {
    return std::make_pair(supporter, supported) < std::make_pair(o.supporter, o.supported);
  }
};

/// Per-object outcome.
struct ObjectSupport {
  int id = 0;
  bool fixed = false;        ///< listed in SupportAnalysisOptions::fixed
  bool floating = false;     ///< touches nothing
  bool unsupported = false;  ///< movable, and no edge into it
  /// Equilibrium in the full scene; known iff `motionless_known` (steq: always; steq-sp: with
  /// report_motionless or when a top-down check needed it).
  bool motionless_known = false;
  bool motionless = false;
  double residual = 0.0;  ///< LP residual (fraction of the weight), when known
  /// steq-sp: the centre of mass lies outside the bottom-up support polygon.
  bool outside_support_polygon = false;
  /// Ids of the objects it interpenetrates deeper than interpenetrationTolerance (ascending;
  /// standing.h: solid bodies do not, so neither is at rest). Decided in every analysis.
  std::vector<int> interpenetrated;
  /// The object's own part of being at rest (standing.h): it touches something and is in
  /// equilibrium as the method sees it (whether it interpenetrates is `interpenetrated`); known
  /// iff `at_rest_known` (steq always; steq-sp with check_rest or report_motionless).
  bool at_rest_known = false;
  bool at_rest = false;
};

/// The result of one analysis.
struct SupportRelation {
  SupportMethod method = SupportMethod::kSupportPolygon;
  std::vector<SupportEdge> edges;      ///< sorted by (supporter, supported), no duplicates
  std::vector<Contact> contacts;       ///< as found by findContacts
  std::vector<ObjectSupport> objects;  ///< in scene order
  std::vector<std::string> warnings;   ///< floating / unsupported objects, LP failures
  EquilibriumStatus lp_status = EquilibriumStatus::kOk;  ///< worst status of all LPs
  int lp_solved = 0;                                     ///< number of LPs solved
  int lp_certified = 0;  ///< of those, decided without CLP (EquilibriumOptions::reuse_bases)

  /// Whether (a, b) is an edge.
  bool supports(int a, int b) const;
  /// The entry of object `id`, or nullptr.
  const ObjectSupport* find(int id) const;
};

/// Runs the analysis (see the file comment).
/// @throws InputError for invalid options or an unusable scene (findContacts, zero gravity).
SupportRelation analyzeSupport(const Scene& scene, const SupportAnalysisOptions& options = {});

/// The same analysis of `scene` with its contacts given: `contacts` must be
/// findContacts(scene, options.contact) (e.g. from updateContacts, contact_detector.h); the
/// detection is skipped. The standing-scene graph's redraws use it.
/// @throws InputError as analyzeSupport, and for a contact naming a body not in the scene.
SupportRelation analyzeSupport(const Scene& scene, std::vector<Contact> contacts,
                               const SupportAnalysisOptions& options);

}  // namespace cairn::reasoning
