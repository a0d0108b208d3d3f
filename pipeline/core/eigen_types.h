#pragma once
// Row-major Eigen aliases. numpy, h5py, HDF5, torch and FLANN are row-major;
// Eigen defaults to column-major, so every [N, D] matrix read from a file is
// one of these (style.md §10): row i is item i.

#include <Eigen/Core>

namespace comand {

using RowMatrixXf =
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXd =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMatrixXi =
    Eigen::Matrix<int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace comand
