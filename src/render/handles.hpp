// Owning handles for the C objects the renderer creates: Cairo surfaces, contexts and font
// options, GObjects (Pango contexts, layouts and fonts) and Pango font descriptions. Each frees
// its object exactly once, on every way out of its scope, so that no renderer function needs a
// try/catch to clean up after an error.
#pragma once

#include <cairo.h>
#include <pango/pangocairo.h>

#include <memory>

namespace hstcad::render::detail {

struct surface_deleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct context_deleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};
struct font_options_deleter {
  void operator()(cairo_font_options_t* o) const { cairo_font_options_destroy(o); }
};
struct gobject_deleter {
  void operator()(gpointer o) const { g_object_unref(o); }
};
struct font_description_deleter {
  void operator()(PangoFontDescription* d) const { pango_font_description_free(d); }
};
struct g_free_deleter {
  void operator()(gpointer p) const { g_free(p); }
};

/// A Cairo surface (released with cairo_surface_destroy).
using surface_ptr = std::unique_ptr<cairo_surface_t, surface_deleter>;
/// A Cairo drawing context (released with cairo_destroy).
using context_ptr = std::unique_ptr<cairo_t, context_deleter>;
/// Cairo font options (released with cairo_font_options_destroy).
using font_options_ptr = std::unique_ptr<cairo_font_options_t, font_options_deleter>;
/// A GObject such as a PangoContext, PangoLayout or PangoFont (released with g_object_unref).
template <class T>
using gobject_ptr = std::unique_ptr<T, gobject_deleter>;
/// A Pango font description (released with pango_font_description_free).
using font_description_ptr = std::unique_ptr<PangoFontDescription, font_description_deleter>;
/// A block GLib allocated (released with g_free).
template <class T>
using g_free_ptr = std::unique_ptr<T, g_free_deleter>;

}  // namespace hstcad::render::detail
