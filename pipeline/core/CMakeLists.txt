# comand_core: errors, file and array I/O, config, logging, parallel loops.
comand_add_library(NAME comand_core
  SRCS
    checkpoint.cc
    config.cc
    options.cc
    error.cc
    file_util.cc
    hdf5_io.cc
    json_io.cc
    logging.cc
    npy_io.cc
    sha256.cc
  PUBLIC_DEPS
    Eigen3::Eigen
    glog::glog
    nlohmann_json::nlohmann_json
    yaml-cpp
    OpenMP::OpenMP_CXX
  PRIVATE_DEPS
    ZLIB::ZLIB
    comand_hdf5
)
