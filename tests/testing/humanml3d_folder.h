#pragma once
// A small HumanML3D-layout folder for tests (target comand_testing_data):
// motions from the synthetic generator as new_joint_vecs/*.npy, texts with
// sub-caption ranges, split files, Mean.npy/Std.npy, and optionally broken
// inputs (NaN, wrong shape, truncated, too short) listed in test.txt.

#include <string>

namespace comand::testing {

struct HumanMl3dFolderOptions {
  int motions = 12;              // clips 000000..; 8/12 train, 2 val, 2 test
  bool broken_inputs = false;    // add bad_nan, bad_shape, bad_cut, bad_short
  bool special_captions = true;  // a 2.5 s sub-caption on 000000, a too-short
                                 // one on 000001, a malformed line on 000002
};

// Writes the folder at `root` (created).
void WriteHumanMl3dFolder(const std::string& root,
                          const HumanMl3dFolderOptions& options = {});

}  // namespace comand::testing
