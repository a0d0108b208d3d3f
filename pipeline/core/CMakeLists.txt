# comand_core: errors, file and array I/O, config, logging, parallel loops.
comand_add_library(NAME comand_core
  SRCS
    error.cc
    file_util.cc
    npy_io.cc
    sha256.cc
  PUBLIC_DEPS
    Eigen3::Eigen
    glog::glog
  PRIVATE_DEPS
    ZLIB::ZLIB
)
