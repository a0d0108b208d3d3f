#pragma once
// PNG scatter plots of 2-d embeddings (t-SNE maps), drawn with cairo.

#include <string>
#include <vector>

#include "pipeline/core/eigen_types.h"

namespace comand::tsne {

// Number of colours in the categorical palette; group g uses colour
// g % kPaletteSize and marker shape g / kPaletteSize (circle, square,
// triangle, diamond, cross, then round again).
constexpr int kPaletteSize = 32;

// Writes a width x height PNG of the points xy [N, 2] f32 (row i = point i;
// the plot keeps the aspect ratio, so distances read the same along both
// axes). group[i] is the colour index of point i, or -1 for an unassigned
// point drawn in grey beneath the others. The legend lists every group in
// [0, max group] with its colour and marker, labelled group_names[g] (or
// "group g" where the name is missing), plus "unassigned" when any point is
// -1; it wraps into more columns when the groups do not fit the height.
// The file is written to a temporary name and renamed onto `path`.
// Throws InputError naming `path` when xy is not [N, 2], group.size() != N,
// a group is < -1, a coordinate is not finite, the size is under 200 x 150,
// or the file cannot be written.
void WriteScatterPng(const std::string& path,
                     const RowMatrixXf& xy,
                     const std::vector<int>& group,
                     const std::vector<std::string>& group_names,
                     const std::string& title,
                     int width = 1000,
                     int height = 800);

}  // namespace comand::tsne
