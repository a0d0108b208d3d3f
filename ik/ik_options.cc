#include "ik/ik_options.h"

namespace comand::ik {

void IkOptions::Check(const ConfigNode& n) const {
  CheckOneOf(n, "method", method, {"ceres", "analytic"});
  CheckGt(n, "position_weight", position_weight, 0);
  CheckGe(n, "rotation_smoothness_weight", rotation_smoothness_weight, 0);
  CheckGe(n, "root_smoothness_weight", root_smoothness_weight, 0);
  CheckGt(n, "twist_weight", twist_weight, 0);
  CheckOneOf(n, "loss", loss, {"none", "huber", "cauchy"});
  CheckGt(n, "loss_scale", loss_scale, 0);
  CheckGe(n, "max_iterations", max_iterations, 0);
  CheckGe(n, "function_tolerance", function_tolerance, 0);
  CheckGe(n, "gradient_tolerance", gradient_tolerance, 0);
  CheckGe(n, "parameter_tolerance", parameter_tolerance, 0);
  CheckOneOf(
      n, "linear_solver", linear_solver, {"sparse_normal_cholesky", "cgnr"});
  CheckGt(n, "foot_threshold", foot_threshold, 0);
}

IkOptions ReadIkOptions(const ConfigNode& n) {
  IkOptions o;
  n.Read("method", &o.method);
  n.Read("position_weight", &o.position_weight);
  n.Read("rotation_smoothness_weight", &o.rotation_smoothness_weight);
  n.Read("root_smoothness_weight", &o.root_smoothness_weight);
  n.Read("twist_weight", &o.twist_weight);
  n.Read("loss", &o.loss);
  n.Read("loss_scale", &o.loss_scale);
  n.Read("max_iterations", &o.max_iterations);
  n.Read("function_tolerance", &o.function_tolerance);
  n.Read("gradient_tolerance", &o.gradient_tolerance);
  n.Read("parameter_tolerance", &o.parameter_tolerance);
  n.Read("linear_solver", &o.linear_solver);
  n.Read("foot_threshold", &o.foot_threshold);
  n.RejectUnknownKeys({"method",
                       "position_weight",
                       "rotation_smoothness_weight",
                       "root_smoothness_weight",
                       "twist_weight",
                       "loss",
                       "loss_scale",
                       "max_iterations",
                       "function_tolerance",
                       "gradient_tolerance",
                       "parameter_tolerance",
                       "linear_solver",
                       "foot_threshold"});
  o.Check(n);
  return o;
}

Json IkOptions::ToJson() const {
  return {{"method", method},
          {"position_weight", position_weight},
          {"rotation_smoothness_weight", rotation_smoothness_weight},
          {"root_smoothness_weight", root_smoothness_weight},
          {"twist_weight", twist_weight},
          {"loss", loss},
          {"loss_scale", loss_scale},
          {"max_iterations", max_iterations},
          {"function_tolerance", function_tolerance},
          {"gradient_tolerance", gradient_tolerance},
          {"parameter_tolerance", parameter_tolerance},
          {"linear_solver", linear_solver},
          {"foot_threshold", foot_threshold}};
}

}  // namespace comand::ik
