#pragma once
/// @file
/// What the removal planner asks of a scene: for a set of objects still on the table and a set of
/// them held still, which objects are not motionless, in which of the m sampled scenes.
///
/// Terms. Objects are numbered by index i = 0..n-1 (n <= 64), index i standing for the object id
/// `objectIds()[i]`; sets of objects are bit masks (ObjectMask, bit i = object i). A *sample* is
/// one of the m sampled concrete scenes; samples whose relevant structure is identical are merged
/// into one *class* with a weight (its number of samples), so probabilities are weighted class
/// counts divided by m. The table is always present and fixed; *fixed* objects (braced by a hand)
/// are treated like the table.
///
/// Two implementations: SupportEdgeModel (cairn/reasoning/support_edge_model.h) propagates the
/// per-sample support edges of the probabilistic support graph; EquilibriumModel
/// (cairn/reasoning/equilibrium_model.h) runs the static-equilibrium analysis on the sampled
/// scenes restricted to the present objects.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cairn::reasoning {

/// A set of objects: bit i stands for object index i.
using ObjectMask = std::uint64_t;

/// The largest number of objects a StabilityModel can hold (bits of ObjectMask).
inline constexpr int kMaxStabilityObjects = 64;

/// Mask with only object index i.
inline constexpr ObjectMask objectBit(int i) { return ObjectMask{1} << i; }

/// Per object, the sample classes in which it is not motionless. Rows are stored for the objects
/// of `objects` only, in ascending index order, `words` 64-bit words per row (bit c = class c).
struct InstabilityMap {
  ObjectMask objects = 0;           ///< objects not motionless in at least one class
  int words = 0;                    ///< words per row: ceil(class count / 64)
  std::vector<std::uint64_t> rows;  ///< popcount(objects) rows of `words` words

  /// The row of object index i, or nullptr when i is motionless in every class.
  const std::uint64_t* row(int i) const;
};

/// The stability queries for one group of objects that no object outside the group can affect
/// (see StabilityModel::view). Not thread-safe (results are cached).
class StabilityView {
 public:
  virtual ~StabilityView() = default;

  /// The group's objects.
  virtual ObjectMask group() const = 0;
  /// Weight (number of samples) of each class; they sum to the model's sample count.
  virtual const std::vector<int>& classWeights() const = 0;
  /// Which of the objects `present & ~fixed` are not motionless, per class, when exactly the
  /// objects `present` of the group are on the table and the objects `fixed` are held still.
  /// Objects of `group() & ~present` have been taken away. Results are cached; the reference
  /// stays valid for the view's lifetime. Any masks are accepted: bits of `present` outside
  /// group() and of `fixed` outside `present` are ignored (both implementations compute on
  /// present & group() and fixed & present).
  virtual const InstabilityMap& unstable(ObjectMask present, ObjectMask fixed) = 0;
};

/// A scene's stability model over m samples (see the file comment).
class StabilityModel {
 public:
  virtual ~StabilityModel() = default;

  /// "support-edges" or "equilibrium".
  virtual std::string name() const = 0;
  /// Object ids by index, ascending.
  virtual const std::vector<int>& objectIds() const = 0;
  /// m, the number of sampled scenes.
  virtual int sampleCount() const = 0;
  /// Per object index, the objects whose state it can affect or be affected by directly in some
  /// sample (symmetric). Objects not connected through these relations are independent.
  virtual std::vector<ObjectMask> interactions() const = 0;
  /// Per object index i, the objects that rest on i (touch it from above, within 45 degrees of
  /// the upward direction) in some sample. Holding such an object still while i is taken away
  /// would mean carrying it; the planner does not brace them unless allowed.
  virtual std::vector<ObjectMask> restingOn() const = 0;
  /// The queries for `group`, a union of connected components of interactions() (bits outside
  /// allObjects() are ignored; an empty group gives a view of no objects).
  /// @throws std::logic_error (a violated precondition, cairn/core/precondition.h) unless
  ///         isClosedGroup(group).
  virtual std::unique_ptr<StabilityView> view(ObjectMask group) const = 0;

  /// Whether `group & allObjects()` is closed under interactions(), i.e. a union of
  /// independentGroups(): what view() requires. Costs one interactions().
  bool isClosedGroup(ObjectMask group) const;

  /// Index of object `id`, or -1.
  int indexOf(int id) const;
  /// Mask of every object.
  ObjectMask allObjects() const;
  /// The connected components of interactions(), each a mask, ordered by lowest index.
  std::vector<ObjectMask> independentGroups() const;
};

}  // namespace cairn::reasoning
