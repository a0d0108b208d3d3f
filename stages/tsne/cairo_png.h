#pragma once
// Internal to comand_tsne (cairo stays a private dependency: this header is
// included by the library's own .cc files only, never by a public header).

#include <string>

#include <cairo.h>

namespace comand::tsne {

// Writes `surface` as a PNG to `path` via a temporary name and a rename, and
// destroys the surface. Throws InputError naming `path` when cairo cannot
// write it (the temporary file is removed).
void WritePngAndDestroy(cairo_surface_t* surface, const std::string& path);

}  // namespace comand::tsne
