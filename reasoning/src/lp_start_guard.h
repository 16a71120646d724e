#pragma once
// Internal: whether a basis may be handed to CLP as the start of its simplex.
//
// EquilibriumLp starts CLP's dual simplex of a one-object LP from a basis kept for an earlier
// LP and mapped onto this one's columns by the nearest contact point (equilibrium_lp.h). Where
// a contact's points nearly coincide (1e-12 m apart: polygons clipped to slivers, the same
// vertex twice within rounding), two mapped columns are nearly equal and the start basis is
// numerically singular without being exactly so. CLP's simplex then overflows in its weight
// updates and stops the process on an assertion (`thisObj <= COIN_DBL_MAX` in
// ClpSimplexPrimal.cpp, `scaleFactor` in ClpPrimalColumnSteepest.cpp: Debian's CLP keeps its
// assertions), which a caller cannot catch. A start is therefore used only when its basis
// matrix is well conditioned; otherwise CLP starts from its own slack basis, which is always
// regular (tests/reasoning/lp_guard_test.cpp).

#include <vector>

#include "lp_certificate.h"

namespace cairn::reasoning::detail {

/// The largest condition number (2-norm, largest over smallest singular value) of a start
/// basis handed to CLP. CLP's own factorization rejects pivots below 1e-8 relative to their
/// column; a basis this well conditioned has none.
constexpr double kMaxStartCondition = 1e8;

/// Whether `basis` (lp.rows entries, a column index or cols + r for row r's logical; see
/// lp_certificate.h) is a regular basis of `lp` with condition number at most
/// kMaxStartCondition and finite entries. False for a malformed basis (wrong size, an index
/// out of range, a column twice).
bool wellConditionedStart(const ComponentLp& lp, const std::vector<int>& basis);

/// Whether every coefficient and right-hand side of `lp` is finite (CLP must not see NaN or
/// infinity: its simplex asserts on them or returns garbage).
bool finiteLp(const ComponentLp& lp, CoinBigIndex entries);

}  // namespace cairn::reasoning::detail
