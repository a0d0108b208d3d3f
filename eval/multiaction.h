#pragma once
// clang-format off
// Multi-action scoring: the torch-free parts of the automatic counterpart of
// the paper's Table 2 user study (written by the evaluate stage to
// evaluate/multiaction.json; the classifier is eval/torch/).
//
// A composed sequence is n actions of S frames each (3 s at 20 fps); the
// boundary between segments i and i+1 is frame (i+1)·S. Joint positions are
// [T, 66] f32 row-major, 22 joints × (x, y, z) in metres, Y up (the
// HumanML3D skeleton: joints 7, 8 ankles, 10, 11 feet).
//
//   actions          clusters whose member windows carry a dominant label
//                    (DominantActions)
//   combinations     `count` ordered draws of n distinct actions
//   transition jerk  mean ‖d³p/dt³‖ over joints at frames within ±h of a
//                    boundary divided by the same mean over the other
//                    frames (JerkAroundBoundaries)
//   foot skating     mean horizontal speed of the ankle and foot joints
//                    between consecutive frames where the joint is below
//                    5 cm in both (FootSkating)
//   baseline         real clips of the same actions concatenated with a
//                    linear cross-fade of the motion features
//                    (CrossFadeConcat)
// clang-format on

#include <cstdint>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::eval {

struct ActionChoice {
  int cluster = -1;    // cluster id
  int label = -1;      // the dominant label of its members
  double share = 0.0;  // fraction of its members with that label
  int size = 0;        // members
};

// For each label, the cluster where it is most dominant (highest share, ties
// to the lower cluster id), kept when that share is at least `min_share`;
// sorted by cluster id. `member_label[i]` is the label of member i of
// `assignment` (−1: none, not counted in the share's numerator but in its
// denominator). Clusters with fewer than `min_size` members are skipped.
std::vector<ActionChoice> DominantActions(
    const std::vector<int32_t>& assignment,
    const std::vector<int32_t>& member_label,
    int k,
    double min_share,
    int min_size = 2);

// `count` sequences of `per_sequence` distinct action indices in
// [0, num_actions), drawn with std::mt19937_64(seed) (a partial
// Fisher–Yates per sequence). Requires per_sequence <= num_actions.
std::vector<std::vector<int>> DrawCombinations(int num_actions,
                                               int per_sequence,
                                               int count,
                                               uint64_t seed);

struct JerkSplit {
  double transition = 0.0;  // mean ‖jerk‖ (m/s³) near the boundaries
  double within = 0.0;      // mean ‖jerk‖ elsewhere
  double ratio = 0.0;       // transition / within (0 when within is 0)
};

// Jerk j[t] = (p[t+3] − 3p[t+2] + 3p[t+1] − p[t])·fps³ per joint, placed at
// time t + 1.5 frames; a sample is "near" when |t + 1.5 − b| <= half_frames
// for some boundary b. Needs at least 4 frames.
JerkSplit JerkAroundBoundaries(const RowMatrixXf& joints,
                               const std::vector<int>& boundaries,
                               double fps,
                               double half_frames);

struct FootSkate {
  double speed = 0.0;          // m/s, mean over contact steps (0 if none)
  double contact_share = 0.0;  // contact steps / all foot steps
};

// Horizontal (x, z) speed of joints 7, 8, 10, 11 between frames t and t+1
// when both heights are below `height` metres.
FootSkate FootSkating(const RowMatrixXf& joints,
                      double fps,
                      double height = 0.05);

// Concatenates clips of S + F rows each (F = fade_frames, even; segment i's
// own frames are rows F/2 .. F/2+S−1 of clip i, the rest are its lead-in and
// lead-out) into n·S rows: outside the fades row t of segment i is clip i's
// row t − i·S + F/2; for t in [b − F/2, b + F/2) around boundary b = (i+1)·S
// it is (1 − w)·clip_i + w·clip_{i+1} with w = (t − b + F/2 + 0.5) / F.
RowMatrixXf CrossFadeConcat(const std::vector<RowMatrixXf>& clips,
                            int segment_frames,
                            int fade_frames);

}  // namespace comand::eval
