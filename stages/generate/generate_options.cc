#include "stages/generate/generate_options.h"

namespace comand::generate {

const OptionList<GenerateOptions>& GenerateOptionFields() {
  using O = GenerateOptions;
  static const OptionList<O> list =
      OptionList<O>()
          .Embed(&O::match, matching::MatchOptionFields())
          .Add(COMAND_OPTION(
              O, multimodality, "make the stochastic-matching draws"))
          .Add(COMAND_OPTION(O,
                             mm_num_samples,
                             "test items of the multimodality set (min with "
                             "the test items)")
                   .Ge(1))
          .Add(COMAND_OPTION(O, mm_num_repeats, "stochastic draws per item")
                   .Ge(2));
  return list;
}

std::vector<OptionDoc> GenerateOptionDocs() {
  return GenerateOptionFields().Docs("generate");
}

Json GenerateOptions::ToJson() const {
  return GenerateOptionFields().ToJson(*this);
}

GenerateOptions ReadGenerateOptions(const ConfigNode& n) {
  return GenerateOptionFields().Read(n);
}

}  // namespace comand::generate
