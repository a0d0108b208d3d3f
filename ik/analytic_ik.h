#pragma once
// The analytic HumanML3D quaternion IK (humanml3d-format.md §6.6–6.7) in
// double precision, on joint positions in any world frame: the reference
// rotations of the fit and the Ceres fitter's warm start.
//
// - Root rotation r[t]: the rotation turning the body's smoothed forward onto
//   +Z. The forward is (0,1,0) × across with across = (left hip − right hip)
//   + (right shoulder − left shoulder), normalised (quirk Q1), smoothed along
//   time by a Gaussian of σ = 20 frames, truncate 4, mode "nearest" (§6.6,
//   the whole clip, quirk Q3), renormalised. Unlike process_file, r[0] is not
//   forced to the identity (quirk Q2 is a property of the features, not of
//   a pose; on a non-canonical input it would be a wrong root rotation).
// - Joint rotations: swing only. Along each chain, starting from R = r:
//   Q[c] = qinv(R) ⊗ qbetween(raw_offset[c], P[c] − P[parent]), R = R ⊗ Q[c]
//   (§6.7). No twist: positions cannot see it.
// - Root position: the input pelvis.
// FK of the result (skeleton_fk.h) puts every bone of the target skeleton
// along the input bone's direction, so it reproduces inputs that already
// have the target bone lengths exactly.

#include "ik/skeleton_fk.h"
#include "pipeline/core/eigen_types.h"

namespace comand::ik {

// A motion on the target skeleton in the convention of skeleton_fk.h.
struct SkeletonMotion {
  RowMatrixXd root_positions;   // [T, 3] m: pelvis in world
  RowMatrixXd local_rotations;  // [T, 88] unit (w, x, y, z); joint 0 = r
};

// Guarded shortest-arc rotation a → b in double (the formula of §4:
// normalize(sqrt(‖a‖²‖b‖²) + a·b, a × b)); a zero input gives the identity
// and antiparallel inputs a 180° turn about an axis perpendicular to a, so a
// finite input always gives a finite unit quaternion (w ≥ 0).
void QuatBetween(const double* a, const double* b, double* q);

// r[t] of every frame of `joints` [T, 66] (T ≥ 1) as [T, 4] (see above).
RowMatrixXd RootHeading(const RowMatrixXd& joints);

// Swing-only local rotations of one frame: joint positions [66] and its root
// rotation r [4] → Q [88] (Q[0] = r). No allocation.
void AnalyticIkFrame(const double* joints,
                     const double* root_rotation,
                     double* local_rotations);

// The analytic IK of a whole motion [T, 66] (T ≥ 1, finite; not checked
// here, see CheckJoints in solver.h). Quaternions of consecutive frames are
// put in the same hemisphere (q and −q are the same rotation) so that they
// can be smoothed and interpolated.
SkeletonMotion AnalyticIk(const RowMatrixXd& joints);

}  // namespace comand::ik
