#pragma once
// PNG strips of stick figures (poses side by side), drawn with cairo like the
// scatter plots (scatter_plot.h): the clusters stage's picture of each
// cluster's nearest sample (clusters/pictures/).

#include <string>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::tsne {

// A line between joints `from` and `to`, in colour 0xRRGGBB.
struct Bone {
  int from = 0, to = 0;
  unsigned rgb = 0x202020;
};

// Writes a PNG of the figures side by side, each in a panel of panel_width x
// panel_height pixels under a caption strip holding `caption`. Each figure
// is [J, 2] f32 joint positions (metres; x to the right, y up), drawn as its
// bones; all figures share one scale (the largest that fits every figure,
// each centred in its panel on its x extent) and one floor line at the
// lowest y. The file is written to a temporary name and renamed onto `path`.
// Throws InputError naming `path` when there is no figure, a figure is not
// [J, 2] with finite values, a bone names a joint outside [0, J), a panel is
// under 40 x 60 pixels, or the file cannot be written.
void WriteStickFiguresPng(const std::string& path,
                          const std::vector<RowMatrixXf>& figures,
                          const std::vector<Bone>& bones,
                          const std::string& caption,
                          int panel_width = 90,
                          int panel_height = 150);

}  // namespace comand::tsne
