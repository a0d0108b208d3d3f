#pragma once
// Options of the IK fit (the future `ik` config section; keys are the field
// names, style.md §4). Weights multiply residuals, so a cost term is
// weight² × residual².

#include <string>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"
#include "pipeline/core/options.h"

namespace comand::ik {

struct IkOptions {
  std::string method = "ceres";  // ceres | analytic (analytic: no fit at all)
  // 1/m: joint position residual FK(t, j) − target(t, j).
  double position_weight = 1.0;
  // Per unit quaternion: second difference Q[t+1] − 2Q[t] + Q[t−1] of every
  // local joint rotation (temporal smoothness of the rotations).
  double rotation_smoothness_weight = 0.1;
  // 1/m: second difference of the root position.
  double root_smoothness_weight = 1.0;
  // Per unit quaternion: twist prior, the component along the rest bone
  // axis of each bone's world rotation, held at the analytic IK's (0: swing
  // only). Positions cannot see twist; this fixes the gauge.
  double twist_weight = 1.0;
  std::string loss = "none";  // none | huber | cauchy, on position residuals
  double loss_scale = 0.03;   // m: where the robust loss starts to bend
  int max_iterations = 10;    // Levenberg–Marquardt iterations per sequence
  double function_tolerance = 1e-4;   // Ceres: relative cost decrease
  double gradient_tolerance = 1e-10;  // Ceres: max-norm of the gradient
  double parameter_tolerance = 1e-8;  // Ceres: relative step size
  // sparse_normal_cholesky (SuiteSparse when built in, else Eigen) | cgnr.
  std::string linear_solver = "sparse_normal_cholesky";
  double foot_threshold = 0.002;  // m²: contacts of the 263-d features

  // Throws InputError naming the first bad field of `node` (its section).
  void Check(const ConfigNode& node) const;
  // The resolved options (the ik stage's params).
  Json ToJson() const;
};

// Reads the `ik` section: absent keys keep their defaults, unknown keys are
// rejected, then Check(). ReadIkOptions(ConfigNode::Detached("...")) gives
// the checked defaults.
IkOptions ReadIkOptions(const ConfigNode& node);
// The fields of the `ik` section.
const OptionList<IkOptions>& IkOptionFields();
std::vector<OptionDoc> IkOptionDocs();

}  // namespace comand::ik
