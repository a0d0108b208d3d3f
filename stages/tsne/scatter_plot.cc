#include "stages/tsne/scatter_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <cairo.h>

#include "pipeline/core/error.h"
#include "stages/tsne/cairo_png.h"

namespace comand::tsne {
namespace {

struct Rgb {
  double r, g, b;
};

// tab10 (its grey made near-black: grey means unassigned), then Kelly's
// high-contrast colours and the darker tab20b/c tones: neighbours in the list
// differ strongly, so consecutive groups separate.
constexpr unsigned kPalette[kPaletteSize] = {
    0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2,
    0x1a1a1a, 0xbcbd22, 0x17becf, 0xf3c300, 0x875692, 0xf38400, 0xa1caf1,
    0xbe0032, 0xc2b280, 0x008856, 0xe68fac, 0x0067a5, 0xf99379, 0x604e97,
    0xb3446c, 0xdcd300, 0x882d17, 0x8db600, 0x654522, 0xe25822, 0x2b3d26,
    0x393b79, 0x637939, 0x843c39, 0x7b4173};
constexpr int kNumShapes = 5;
constexpr Rgb kGrey = {0.72, 0.72, 0.72};

Rgb Colour(int group) {
  if (group < 0) return kGrey;
  const unsigned c = kPalette[group % kPaletteSize];
  return {((c >> 16) & 0xff) / 255.0,
          ((c >> 8) & 0xff) / 255.0,
          (c & 0xff) / 255.0};
}

// Adds the path of group's marker centred at (x, y), radius r.
void MarkerPath(cairo_t* cr, int group, double x, double y, double r) {
  const int shape = group < 0 ? 0 : (group / kPaletteSize) % kNumShapes;
  switch (shape) {
    case 0:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, r, 0, 2 * M_PI);
      break;
    case 1:
      cairo_rectangle(cr, x - 0.9 * r, y - 0.9 * r, 1.8 * r, 1.8 * r);
      break;
    case 2:
      cairo_move_to(cr, x, y - 1.2 * r);
      cairo_line_to(cr, x + 1.1 * r, y + 0.8 * r);
      cairo_line_to(cr, x - 1.1 * r, y + 0.8 * r);
      cairo_close_path(cr);
      break;
    case 3:
      cairo_move_to(cr, x, y - 1.3 * r);
      cairo_line_to(cr, x + 1.1 * r, y);
      cairo_line_to(cr, x, y + 1.3 * r);
      cairo_line_to(cr, x - 1.1 * r, y);
      cairo_close_path(cr);
      break;
    default: {  // a thick plus, filled
      const double a = 1.2 * r, b = 0.4 * r;
      cairo_rectangle(cr, x - a, y - b, 2 * a, 2 * b);
      cairo_rectangle(cr, x - b, y - a, 2 * b, 2 * a);
      break;
    }
  }
}

void CheckPlotInput(const std::string& path,
                    const RowMatrixXf& xy,
                    const std::vector<int>& group,
                    int width,
                    int height) {
  if (xy.cols() != 2) {
    throw InputError(path,
                     "xy",
                     "expected shape [N, 2], got [" +
                         std::to_string(xy.rows()) + ", " +
                         std::to_string(xy.cols()) + "]");
  }
  if (static_cast<Eigen::Index>(group.size()) != xy.rows()) {
    throw InputError(path,
                     "group",
                     "expected " + std::to_string(xy.rows()) +
                         " entries (one per point), got " +
                         std::to_string(group.size()));
  }
  for (size_t i = 0; i < group.size(); ++i) {
    if (group[i] < -1) {
      throw InputError(path,
                       "group",
                       "expected >= -1, got " + std::to_string(group[i]) +
                           " at point " + std::to_string(i));
    }
  }
  if (!xy.allFinite()) {
    throw InputError(path, "xy", "contains a non-finite coordinate");
  }
  if (width < 200 || height < 150) {
    throw InputError(path,
                     "size",
                     "expected at least 200 x 150 pixels, got " +
                         std::to_string(width) + " x " +
                         std::to_string(height));
  }
}

struct LegendEntry {
  int group;  // -1: unassigned
  std::string label;
};

// Legend layout: entries in columns of rows_per_column rows.
struct Legend {
  std::vector<LegendEntry> entries;
  int rows_per_column = 1;
  double column_width = 0, row_height = 16, font_size = 12;
  double Width() const {
    const int columns =
        (static_cast<int>(entries.size()) + rows_per_column - 1) /
        rows_per_column;
    return columns * column_width + 12;
  }
};

Legend LayoutLegend(cairo_t* cr,
                    const std::vector<int>& group,
                    const std::vector<std::string>& names,
                    double available_height) {
  Legend legend;
  const int max_group =
      group.empty() ? -1 : *std::max_element(group.begin(), group.end());
  for (int g = 0; g <= max_group; ++g) {
    const bool named = g < static_cast<int>(names.size()) && !names[g].empty();
    legend.entries.push_back(
        {g, named ? names[g] : "group " + std::to_string(g)});
  }
  if (std::find(group.begin(), group.end(), -1) != group.end()) {
    legend.entries.push_back({-1, "unassigned"});
  }
  if (legend.entries.size() > 40) {  // many groups: smaller rows
    legend.font_size = 10;
    legend.row_height = 13;
  }
  legend.rows_per_column = std::max(
      1, static_cast<int>((available_height - 12) / legend.row_height));
  cairo_select_font_face(
      cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, legend.font_size);
  double text_width = 0;
  for (const LegendEntry& e : legend.entries) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, e.label.c_str(), &ext);
    text_width = std::max(text_width, ext.x_advance);
  }
  legend.column_width = std::min(text_width, 220.0) + 30;
  return legend;
}

void DrawLegend(cairo_t* cr, const Legend& legend, double x0, double y0) {
  const int n = static_cast<int>(legend.entries.size());
  if (n == 0) return;
  const int rows = std::min(n, legend.rows_per_column);
  const double box_w = legend.Width() - 4;
  const double box_h = rows * legend.row_height + 12;
  cairo_rectangle(cr, x0, y0, box_w, box_h);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  cairo_set_font_size(cr, legend.font_size);
  for (int k = 0; k < n; ++k) {
    const LegendEntry& e = legend.entries[k];
    const double cx =
        x0 + 6 + (k / legend.rows_per_column) * legend.column_width;
    const double cy =
        y0 + 6 + (k % legend.rows_per_column + 0.5) * legend.row_height;
    const Rgb c = Colour(e.group);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    MarkerPath(cr, e.group, cx + 8, cy, 4.5);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_save(cr);
    cairo_rectangle(cr,
                    cx + 20,
                    cy - legend.row_height,
                    legend.column_width - 24,
                    2 * legend.row_height);
    cairo_clip(cr);  // clips over-long names to their column
    cairo_move_to(cr, cx + 20, cy + legend.font_size * 0.35);
    cairo_show_text(cr, e.label.c_str());
    cairo_restore(cr);
  }
}

void DrawPoints(cairo_t* cr,
                const RowMatrixXf& xy,
                const std::vector<int>& group,
                double left,
                double top,
                double plot_w,
                double plot_h) {
  const Eigen::Index n = xy.rows();
  if (n == 0) return;
  const double min_x = xy.col(0).minCoeff(), max_x = xy.col(0).maxCoeff();
  const double min_y = xy.col(1).minCoeff(), max_y = xy.col(1).maxCoeff();
  const double span = std::max({max_x - min_x, max_y - min_y, 1e-12});
  const double scale = std::min(plot_w, plot_h) / span;
  const double ox = left + 0.5 * (plot_w - (max_x - min_x) * scale);
  const double oy = top + 0.5 * (plot_h - (max_y - min_y) * scale);
  const double r = std::clamp(4.0 * std::sqrt(500.0 / n), 1.5, 4.5);
  // Grey first so the groups stay visible on top; then in index order.
  for (int pass = 0; pass < 2; ++pass) {
    for (Eigen::Index i = 0; i < n; ++i) {
      if ((group[i] < 0) != (pass == 0)) continue;
      const double px = ox + (xy(i, 0) - min_x) * scale;
      const double py = oy + (max_y - xy(i, 1)) * scale;  // y up
      const Rgb c = Colour(group[i]);
      cairo_set_source_rgba(cr, c.r, c.g, c.b, 0.85);
      MarkerPath(cr, group[i], px, py, r);
      cairo_fill(cr);
    }
  }
}

}  // namespace

void WriteScatterPng(const std::string& path,
                     const RowMatrixXf& xy,
                     const std::vector<int>& group,
                     const std::vector<std::string>& group_names,
                     const std::string& title,
                     int width,
                     int height) {
  CheckPlotInput(path, xy, group, width, height);
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  const double title_h = 40, margin = 16;
  cairo_select_font_face(
      cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 18);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, title.c_str(), &ext);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, std::max(margin, 0.5 * (width - ext.x_advance)), 27);
  cairo_show_text(cr, title.c_str());

  const Legend legend =
      LayoutLegend(cr, group, group_names, height - title_h - margin);
  // The legend may take at most half the width; the plot gets the rest.
  const double legend_w =
      legend.entries.empty() ? 0 : std::min(legend.Width(), 0.5 * width);
  const double plot_w = width - legend_w - 3 * margin;
  const double plot_h = height - title_h - margin;
  cairo_rectangle(cr, margin, title_h, plot_w, plot_h);
  cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  DrawPoints(cr, xy, group, margin + 6, title_h + 6, plot_w - 12, plot_h - 12);
  DrawLegend(cr, legend, width - legend_w - margin, title_h);

  cairo_destroy(cr);
  WritePngAndDestroy(surface, path);
}

}  // namespace comand::tsne
