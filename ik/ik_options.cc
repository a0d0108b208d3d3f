#include "ik/ik_options.h"

namespace comand::ik {

const OptionList<IkOptions>& IkOptionFields() {
  using O = IkOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(O, method, "analytic: no fit at all")
                   .OneOf({"ceres", "analytic"}))
          .Add(COMAND_OPTION(O,
                             position_weight,
                             "1/m: joint position residual FK - target")
                   .Gt(0))
          .Add(COMAND_OPTION(O,
                             rotation_smoothness_weight,
                             "per unit quaternion: second difference of "
                             "every local joint rotation")
                   .Ge(0))
          .Add(COMAND_OPTION(O,
                             root_smoothness_weight,
                             "1/m: second difference of the root position")
                   .Ge(0))
          .Add(COMAND_OPTION(O,
                             twist_weight,
                             "per unit quaternion: twist prior about each "
                             "rest bone axis, held at the analytic IK's")
                   .Gt(0))
          .Add(COMAND_OPTION(O, loss, "robust loss on position residuals")
                   .OneOf({"none", "huber", "cauchy"}))
          .Add(COMAND_OPTION(
                   O, loss_scale, "m: where the robust loss starts to bend")
                   .Gt(0))
          .Add(COMAND_OPTION(O,
                             max_iterations,
                             "Levenberg-Marquardt iterations per sequence")
                   .Ge(0))
          .Add(COMAND_OPTION(
                   O, function_tolerance, "Ceres: relative cost decrease")
                   .Ge(0))
          .Add(COMAND_OPTION(
                   O, gradient_tolerance, "Ceres: max-norm of the gradient")
                   .Ge(0))
          .Add(
              COMAND_OPTION(O, parameter_tolerance, "Ceres: relative step size")
                  .Ge(0))
          .Add(COMAND_OPTION(O,
                             linear_solver,
                             "Ceres linear solver (SuiteSparse when built in, "
                             "else Eigen)")
                   .OneOf({"sparse_normal_cholesky", "cgnr"}))
          .Add(COMAND_OPTION(
                   O, foot_threshold, "m^2: contacts of the 263-d features")
                   .Gt(0));
  return list;
}

std::vector<OptionDoc> IkOptionDocs() { return IkOptionFields().Docs("ik"); }

void IkOptions::Check(const ConfigNode& n) const {
  IkOptionFields().CheckRanges(*this, n);
}

IkOptions ReadIkOptions(const ConfigNode& n) {
  return IkOptionFields().Read(n);
}

Json IkOptions::ToJson() const { return IkOptionFields().ToJson(*this); }

}  // namespace comand::ik
