# comand_tsne: t-SNE embeddings (exact and Barnes-Hut), their scatter plots
# and the stick-figure strips of the clusters stage.
# Cairo is a private dependency: no cairo type appears in a header.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

comand_add_library(NAME comand_tsne
  SRCS
    cairo_png.cc
    scatter_plot.cc
    stick_figures.cc
    tsne.cc
    tsne_gradient.cc
  PUBLIC_DEPS
    comand_core
  PRIVATE_DEPS
    OpenMP::OpenMP_CXX
    PkgConfig::CAIRO
)
