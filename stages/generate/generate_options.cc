#include "stages/generate/generate_options.h"

#include <string>
#include <vector>

namespace comand::generate {

GenerateOptions ReadGenerateOptions(const ConfigNode& n) {
  GenerateOptions o;
  o.match = matching::ReadMatchOptions(n);
  n.Read("multimodality", &o.multimodality);
  n.Read("mm_num_samples", &o.mm_num_samples);
  n.Read("mm_num_repeats", &o.mm_num_repeats);
  std::vector<std::string> keys(matching::kMatchOptionKeys.begin(),
                                matching::kMatchOptionKeys.end());
  keys.insert(keys.end(),
              {"multimodality", "mm_num_samples", "mm_num_repeats"});
  n.RejectUnknownKeys(keys);
  CheckGe(n, "mm_num_samples", static_cast<double>(o.mm_num_samples), 1);
  CheckGe(n, "mm_num_repeats", static_cast<double>(o.mm_num_repeats), 2);
  return o;
}

}  // namespace comand::generate
