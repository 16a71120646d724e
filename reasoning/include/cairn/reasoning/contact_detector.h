#pragma once
/// @file
/// Contact detection in a concrete scene: which bodies touch, and the contact regions.
///
/// Bodies: the table is a fixed slab below its plane, unbounded downwards and bounded laterally
/// by its hull (grown by `table_hull_margin`; unbounded when the hull is empty); the objects
/// are boxes, cylinders and spheres. Pipeline:
///  1. broad phase: bounding boxes grown by delta (objects), lowest point against the plane
///     (table);
///  2. narrow phase, per pair: the contact normal n and the signed distance d, the maximum over
///     unit directions u of the separation min_B u·y − max_A u·x (for convex bodies this is the
///     distance when apart and minus the penetration depth when overlapping). Exact routines:
///     table–any (n = table normal), sphere–any (closest point), box–box (separating axis test;
///     exact for penetration); box–cylinder and cylinder–cylinder evaluate the analytic
///     candidate axes plus FCL's GJK witness direction and refine by a local search on the unit
///     sphere. FCL's EPA is never used (it fails on nearly touching pairs);
///  3. a pair is in contact when d < delta;
///  4. the contact region: each body's support feature along ±n (the part of its surface within
///     `feature_depth` plus the penetration depth of its extreme point along n; a face within
///     `feature_angle` of facing n is taken whole: box face / edge / vertex, cylinder cap
///     polygon / side segment (a strip when penetrating) / rim point, sphere point, table hull),
///     both projected onto the contact plane and intersected (convex clipping, tolerance
///     `overlap_tolerance`). When the features do not overlap, the witness points' midpoint is
///     the single contact point.

#include <string>
#include <vector>

#include "cairn/core/scene.h"
#include "cairn/reasoning/contact.h"

namespace cairn::reasoning {

/// Options of findContacts. Lengths in metres, angles in radians.
struct ContactOptions {
  /// Contact threshold: bodies whose surfaces are closer than this (or penetrate) touch.
  /// About 1 cm, the scale of the fitting error of primitives on Kinect data.
  double delta = 0.01;
  /// A face (box face, cylinder cap or side) within this angle of facing the contact normal is
  /// taken whole as the contact feature (tolerates imperfectly fitted orientations).
  double feature_angle = 10.0 * 3.14159265358979323846 / 180.0;
  /// Depth below a body's extreme point (plus the penetration depth) that still belongs to
  /// its contact feature.
  double feature_depth = 0.001;
  /// Tolerance of the 2-D feature intersection (touching features intersect).
  double overlap_tolerance = 0.001;
  /// Growth of the table hull (its points stop short of the real edge).
  double table_hull_margin = 0.01;
  /// Vertices of the polygon that approximates a cylinder cap (>= 8).
  int cylinder_segments = 16;
  /// Most vertices a contact region keeps (>= 3): larger regions are decimated, dropping the
  /// vertex that loses the least area, which keeps the equilibrium LPs small.
  int max_points = 8;

  /// True if every field is usable; otherwise false with the reason in *why (if not null).
  bool isValid(std::string* why) const;
};

/// All contacts of the scene, sorted by (body_a, body_b); at most one contact per pair.
/// @throws InputError if the options are invalid, the table or an object's primitive is
///         unusable (Primitive::problem, Table::problem), or object ids are < 2 or repeated.
std::vector<Contact> findContacts(const Scene& scene, const ContactOptions& options = {});

/// findContacts(scene, options), given `previous` = findContacts(before, options) of a scene
/// `before` that differs from `scene` only in the primitives of the objects `changed` (ids;
/// the same objects, table and gravity otherwise): detection is pairwise, so the contacts
/// between unchanged objects (and with the table) are taken from `previous` and only the pairs
/// with a changed object are detected again. The result is the same as findContacts'. Ids in
/// `changed` that name no object are ignored. Used by the standing-scene graph's redraws.
/// @throws InputError as findContacts.
std::vector<Contact> updateContacts(const Scene& scene, const std::vector<Contact>& previous,
                                    const std::vector<int>& changed,
                                    const ContactOptions& options = {});

/// Throws InputError unless the scene is usable for contact detection (see findContacts).
void validateScene(const Scene& scene);

}  // namespace cairn::reasoning
