#include "stages/tsne/stick_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <cairo.h>

#include "pipeline/core/error.h"
#include "stages/tsne/cairo_png.h"

namespace comand::tsne {
namespace {

constexpr double kCaptionHeight = 18, kMargin = 8;

void CheckFigures(const std::string& path,
                  const std::vector<RowMatrixXf>& figures,
                  const std::vector<Bone>& bones,
                  int panel_width,
                  int panel_height) {
  if (figures.empty()) throw InputError(path, "figures", "no figure to draw");
  for (size_t f = 0; f < figures.size(); ++f) {
    const RowMatrixXf& j = figures[f];
    if (j.cols() != 2 || j.rows() == 0 || !j.allFinite()) {
      throw InputError(path,
                       "figures[" + std::to_string(f) + "]",
                       "expected finite [J, 2] joints, got [" +
                           std::to_string(j.rows()) + ", " +
                           std::to_string(j.cols()) + "]");
    }
    for (const Bone& b : bones) {
      if (b.from < 0 || b.to < 0 || b.from >= j.rows() || b.to >= j.rows()) {
        throw InputError(path,
                         "bones",
                         "joint " + std::to_string(std::max(b.from, b.to)) +
                             " outside [0, " + std::to_string(j.rows()) + ")");
      }
    }
  }
  if (panel_width < 40 || panel_height < 60) {
    throw InputError(path,
                     "size",
                     "expected panels of at least 40 x 60 pixels, got " +
                         std::to_string(panel_width) + " x " +
                         std::to_string(panel_height));
  }
}

// The common scale (pixels per metre) and the lowest y of the figures.
void Fit(const std::vector<RowMatrixXf>& figures,
         double w,
         double h,
         double* scale,
         double* floor_y) {
  double half_width = 1e-3, low = figures[0].col(1).minCoeff(),
         high = figures[0].col(1).maxCoeff();
  for (const RowMatrixXf& j : figures) {
    half_width = std::max(
        half_width, 0.5 * double(j.col(0).maxCoeff() - j.col(0).minCoeff()));
    low = std::min(low, double(j.col(1).minCoeff()));
    high = std::max(high, double(j.col(1).maxCoeff()));
  }
  *scale = std::min(0.5 * w / half_width, h / std::max(high - low, 1e-3));
  *floor_y = low;
}

void DrawFigure(cairo_t* cr,
                const RowMatrixXf& j,
                const std::vector<Bone>& bones,
                double scale,
                double floor_y,
                double centre_px,
                double floor_px) {
  const double mid = 0.5 * (j.col(0).maxCoeff() + j.col(0).minCoeff());
  auto px = [&](int k) { return centre_px + scale * (j(k, 0) - mid); };
  auto py = [&](int k) { return floor_px - scale * (j(k, 1) - floor_y); };
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_width(cr, 2.5);
  for (const Bone& b : bones) {
    cairo_set_source_rgb(cr,
                         ((b.rgb >> 16) & 0xff) / 255.0,
                         ((b.rgb >> 8) & 0xff) / 255.0,
                         (b.rgb & 0xff) / 255.0);
    cairo_move_to(cr, px(b.from), py(b.from));
    cairo_line_to(cr, px(b.to), py(b.to));
    cairo_stroke(cr);
  }
}

}  // namespace

void WriteStickFiguresPng(const std::string& path,
                          const std::vector<RowMatrixXf>& figures,
                          const std::vector<Bone>& bones,
                          const std::string& caption,
                          int panel_width,
                          int panel_height) {
  CheckFigures(path, figures, bones, panel_width, panel_height);
  const int n = static_cast<int>(figures.size());
  const int width = n * panel_width,
            height = panel_height + static_cast<int>(kCaptionHeight);
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(
      cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, 4, 13);
  cairo_show_text(cr, caption.c_str());

  double scale = 1, floor_y = 0;
  Fit(figures,
      panel_width - 2 * kMargin,
      panel_height - 2 * kMargin,
      &scale,
      &floor_y);
  const double floor_px = height - kMargin;
  cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
  cairo_set_line_width(cr, 1);
  cairo_move_to(cr, 0, floor_px + 0.5);
  cairo_line_to(cr, width, floor_px + 0.5);
  cairo_stroke(cr);
  for (int f = 0; f < n; ++f) {
    DrawFigure(cr,
               figures[f],
               bones,
               scale,
               floor_y,
               (f + 0.5) * panel_width,
               floor_px);
  }
  cairo_destroy(cr);
  WritePngAndDestroy(surface, path);
}

}  // namespace comand::tsne
