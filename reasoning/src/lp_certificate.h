#pragma once
// Internal: certificates that decide an equilibrium LP (equilibrium_check.h) from a basis of an
// earlier LP of the same structure, without running the simplex.
//
// The LP (one component of k objects, R = 6k rows, column-major as given to CLP):
//     min sum(s)  s.t.  A f + s⁺ − s⁻ = b,  f, s⁺, s⁻ >= 0
// with F force columns first, then the 2R slack columns (+e_r, −e_r per row r, cost 1). A basis
// is R entries: a column index (< cols) or cols + r for the logical of row r (CLP's row
// activity variable; the rows are equalities, so it is fixed at 0).
//
// The certificates are checked in double on the new LP's own coefficients; the basis only
// proposes them, so a stale or wrong basis can only make them fail, never give a wrong answer:
//  - kMotionless: forces f >= 0 (the basic solution, negative entries cut to 0) whose total
//    slack T = sum |b − A f| is <= tolerance / 2. Then the LP optimum is <= T, so in every
//    optimal solution each object's residual (a part of the optimum) is <= tolerance / 2: every
//    object of the component is motionless, as the simplex would find.
//  - kOptimal: otherwise T is the optimum and the basis decides each object's residual:
//    a dual vector y' with A^T y' < 0 strictly (checked with margins far above the rounding
//    error) proves by weak duality the lower bound L = b^T y' / max(1, max |y'_r|) <= optimum,
//    and T <= L + 1e-7 (1 + T). One object: its residual is the optimum; decided (not
//    motionless) when L > tolerance + 1e-5 (beyond CLP's accuracy). More objects: the optimum
//    must be unique, so that CLP's optimal solution is the basic one too: basic values
//    >= −1e-9, basic row logicals within 1e-9 of 0, and every non-basic column with a reduced
//    cost > 1e-9 (relative); decided when every object's residual is more than 1e-5 away from
//    the tolerance.
// Anything else: kUndecided (solve the LP).

#include <ClpSimplex.hpp>
#include <vector>

namespace cairn::reasoning::detail {

/// One component LP in CLP's column-major form (see the file comment).
struct ComponentLp {
  int rows = 0;
  int cols = 0;           ///< force_columns + 2 * rows
  int force_columns = 0;  ///< columns [0, force_columns) are forces, the rest slacks
  const CoinBigIndex* start = nullptr;
  const int* index = nullptr;
  const double* value = nullptr;
  const double* rhs = nullptr;  ///< b, `rows` entries
};

enum class LpVerdict { kUndecided, kMotionless, kOptimal };

/// A decided LP: the solution the certificate found.
struct LpCertificate {
  LpVerdict verdict = LpVerdict::kUndecided;
  std::vector<double> force;     ///< per force column, >= 0 (verdict != kUndecided)
  std::vector<double> residual;  ///< per object of the component: sum of its rows' |b − A f|
                                 ///< (motionless iff <= tolerance)
};

/// Tries to decide `lp` from `basis` (rows entries, see the file comment) for the motionless
/// threshold `tolerance` (> 0). Reuses the buffers of *out.
void certifyFromBasis(const ComponentLp& lp, const std::vector<int>& basis, double tolerance,
                      LpCertificate* out);

/// The optimal basis of the model CLP just solved (rows entries, see the file comment); empty
/// if CLP's status arrays do not hold exactly `rows` basic variables.
void basisOf(ClpSimplex& model, int rows, int cols, std::vector<int>* basis);

}  // namespace cairn::reasoning::detail
