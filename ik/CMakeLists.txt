# comand_ik: analytic HumanML3D IK and the Ceres IK fitter (issue #6).
find_package(Ceres REQUIRED)
# Debian's Ceres exports ATLAS's Fortran BLAS (libf77blas, libatlas) in its
# link interface; loaded before OpenBLAS they would take every dgemm_/dsyrk_
# call in the binary (single-threaded ATLAS). Drop them: the Fortran BLAS
# symbols then come from libblas.so.3, which the set-up points at the OpenMP
# OpenBLAS (style.md §11).
get_target_property(comand_ceres_libs Ceres::ceres INTERFACE_LINK_LIBRARIES)
list(FILTER comand_ceres_libs EXCLUDE REGEX "libf77blas|libatlas")
set_target_properties(Ceres::ceres PROPERTIES
  INTERFACE_LINK_LIBRARIES "${comand_ceres_libs}")
comand_add_library(NAME comand_ik
  SRCS
    analytic_ik.cc
    bvh_export.cc
    ik_costs.cc
    ik_options.cc
    skeleton_fk.cc
    solver.cc
  PUBLIC_DEPS
    comand_core
    comand_motion
    comand_mocap
    Ceres::ceres
  PRIVATE_DEPS
    OpenMP::OpenMP_CXX
)
