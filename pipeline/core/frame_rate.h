#pragma once
// The frame rate of every motion the pipeline holds, defined once: HumanML3D's
// 20 fps (humanml3d-format.md). BVH clips are resampled to it on import, the
// synthetic generator writes it, and one latent covers one second, so
// kFramesPerSecond frames (models.md §1.4): latent window j is centred at
// frame kFramesPerSecond·j + kFramesPerSecond/2.

namespace comand {

constexpr int kFramesPerSecond = 20;
// The same as a double, for times in seconds: frame = seconds · kFps.
constexpr double kFps = kFramesPerSecond;

}  // namespace comand
