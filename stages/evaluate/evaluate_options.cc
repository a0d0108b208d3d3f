#include "stages/evaluate/evaluate_options.h"

namespace comand::evaluate {

const OptionList<MultiActionOptions>& MultiActionOptionFields() {
  using O = MultiActionOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION_KEY(O,
                                 enabled,
                                 "multiaction",
                                 "score composed 2- and 3-action sequences"))
          .Add(COMAND_OPTION_KEY(O,
                                 sequences,
                                 "multiaction_sequences",
                                 "composed sequences per setting")
                   .Ge(1))
          .Add(COMAND_OPTION_KEY(O,
                                 min_share,
                                 "multiaction_min_share",
                                 "a cluster is an action when this share of "
                                 "its windows carries one label")
                   .Ge(0)
                   .Le(1))
          .Add(COMAND_OPTION(O, classifier_steps, "action classifier steps")
                   .Ge(1))
          .Add(
              COMAND_OPTION(O, classifier_hidden, "action classifier GRU width")
                  .Ge(1));
  return list;
}

const OptionList<EvaluateOptions>& EvaluateOptionFields() {
  using O = EvaluateOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Add(COMAND_OPTION(O, replications, "whole procedure repeated (§5.8)")
                   .Ge(1))
          .Add(COMAND_OPTION(O,
                             crops_per_item,
                             "visits of each test item per pass (§11.2)")
                   .Ge(1))
          .Add(COMAND_OPTION(
                   O, batch_size, "evaluator batch (does not change numbers)")
                   .Ge(1)
                   .NotParam())
          .EmbedAs(&O::multiaction, MultiActionOptionFields(), "multiaction");
  return list;
}

std::vector<OptionDoc> EvaluateOptionDocs() {
  return EvaluateOptionFields().Docs("evaluate");
}

Json MultiActionOptions::ToJson() const {
  return MultiActionOptionFields().ToJson(*this, /*by_name=*/true);
}

Json EvaluateOptions::ToJson() const {
  return EvaluateOptionFields().ToJson(*this);
}

EvaluateOptions ReadEvaluateOptions(const ConfigNode& n) {
  return EvaluateOptionFields().Read(n);
}

}  // namespace comand::evaluate
