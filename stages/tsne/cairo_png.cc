#include "stages/tsne/cairo_png.h"

#include <cstdio>

#include "pipeline/core/error.h"
#include "pipeline/core/file_util.h"

namespace comand::tsne {

void WritePngAndDestroy(cairo_surface_t* surface, const std::string& path) {
  const std::string tmp = TempPathFor(path);
  const cairo_status_t status =
      cairo_surface_write_to_png(surface, tmp.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    std::remove(tmp.c_str());
    throw InputError(
        path,
        "",
        std::string("cannot write PNG: ") + cairo_status_to_string(status));
  }
  CommitFile(tmp, path);
}

}  // namespace comand::tsne
