// The Pango text engine and the measurer built on it.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>

#include "render/detail.hpp"
#include "render/render.hpp"

namespace hstcad::render {
namespace detail {

namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return r;
}

// fontconfig's generic aliases, always resolvable.
bool generic_family(const std::string& lower_name) {
  return lower_name == "sans" || lower_name == "sans-serif" || lower_name == "serif" ||
         lower_name == "monospace" || lower_name == "mono" || lower_name == "system-ui";
}

}  // namespace

text_engine::text_engine(std::string mono_family) : mono_(std::move(mono_family)) {
  map_ = pango_cairo_font_map_get_default();
  ctx_.reset(pango_font_map_create_context(map_));
  pango_cairo_context_set_resolution(ctx_.get(), 72.0);
  const font_options_ptr o(cairo_font_options_create());
  cairo_font_options_set_hint_metrics(o.get(), CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(o.get(), CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_antialias(o.get(), CAIRO_ANTIALIAS_GRAY);
  pango_cairo_context_set_font_options(ctx_.get(), o.get());
  pango_context_set_round_glyph_positions(ctx_.get(), FALSE);
  pango_context_set_base_dir(ctx_.get(), PANGO_DIRECTION_LTR);
  layout_.reset(pango_layout_new(ctx_.get()));

  PangoFontFamily** fams = nullptr;
  int n = 0;
  pango_font_map_list_families(map_, &fams, &n);
  const g_free_ptr<PangoFontFamily*> owned(fams);
  for (int i = 0; i < n; ++i) families_.insert(lower(pango_font_family_get_name(fams[i])));
}

void text_engine::check_family(const std::string& family) {
  if (checked_.count(family)) return;
  const std::string l = lower(family);
  if (!families_.count(l) && !generic_family(l)) {
    throw std::runtime_error("font family \"" + family +
                             "\" not found by fontconfig (install it or name another)");
  }
  // What fontconfig actually gives for it must be that family (or, for an alias, anything).
  if (!generic_family(l)) {
    const font_description_ptr d(pango_font_description_new());
    pango_font_description_set_family(d.get(), family.c_str());
    pango_font_description_set_absolute_size(d.get(), 10 * PANGO_SCALE);
    const gobject_ptr<PangoFont> font(pango_font_map_load_font(map_, ctx_.get(), d.get()));
    std::string got;
    if (font) {
      const font_description_ptr fd(pango_font_describe(font.get()));
      if (const char* fam = pango_font_description_get_family(fd.get())) got = fam;
    }
    if (lower(got) != l) {
      throw std::runtime_error("font family \"" + family + "\" resolves to \"" + got + "\" in fontconfig");
    }
  }
  checked_.insert(family);
}

const PangoFontDescription* text_engine::description(const report::font& f) {
  const std::string& family = f.monospace ? mono_ : f.family;
  std::string key = family;
  key += '|';
  key += std::to_string(f.size_pt);
  key += f.bold ? "|b" : "|r";
  key += f.italic ? "|i" : "|u";
  if (auto it = descs_.find(key); it != descs_.end()) return it->second.get();
  check_family(family);
  if (!(f.size_pt > 0))
    throw std::runtime_error("font size must be positive, got " + std::to_string(f.size_pt));
  font_description_ptr d(pango_font_description_new());
  pango_font_description_set_family(d.get(), family.c_str());
  pango_font_description_set_absolute_size(d.get(), f.size_pt * PANGO_SCALE);  // 1 device unit = 1 pt
  pango_font_description_set_weight(d.get(), f.bold ? PANGO_WEIGHT_BOLD : PANGO_WEIGHT_NORMAL);
  pango_font_description_set_style(d.get(), f.italic ? PANGO_STYLE_ITALIC : PANGO_STYLE_NORMAL);
  return descs_.emplace(key, std::move(d)).first->second.get();
}

void text_engine::set(std::string_view text, const report::font& f) {
  pango_layout_set_font_description(layout_.get(), description(f));
  pango_layout_set_text(layout_.get(), text.data(), static_cast<int>(text.size()));
}

const text_engine::metrics& text_engine::font_metrics(const report::font& f) {
  const std::string key = (f.monospace ? mono_ : f.family) + '|' + std::to_string(f.size_pt) +
                          (f.bold ? "b" : "r") + (f.italic ? "i" : "u");
  if (auto it = metrics_.find(key); it != metrics_.end()) return it->second;
  set("Hg", f);
  PangoRectangle logical;
  pango_layout_get_extents(layout_.get(), nullptr, &logical);
  metrics m;
  m.line_h_pt = static_cast<double>(logical.height) / PANGO_SCALE;
  m.baseline_pt = static_cast<double>(pango_layout_get_baseline(layout_.get())) / PANGO_SCALE;
  return metrics_.emplace(key, m).first->second;
}

double text_engine::width_mm(std::string_view text, const report::font& f) {
  set(text, f);
  PangoRectangle logical;
  pango_layout_get_extents(layout_.get(), nullptr, &logical);
  return static_cast<double>(logical.width) / PANGO_SCALE * mm_per_pt;
}

double text_engine::line_height_mm(const report::font& f) {
  return font_metrics(f).line_h_pt * mm_per_pt;
}

void text_engine::draw(cairo_t* cr, double x_mm, double y_mm, std::string_view text, const report::font& f) {
  if (text.empty()) return;
  const double ref_baseline = font_metrics(f).baseline_pt;
  cairo_save(cr);
  cairo_translate(cr, x_mm, y_mm);
  cairo_scale(cr, mm_per_pt, mm_per_pt);  // user units = points = Pango device units
  pango_cairo_update_context(cr, ctx_.get());
  pango_layout_context_changed(layout_.get());
  set(text, f);
  const double baseline = static_cast<double>(pango_layout_get_baseline(layout_.get())) / PANGO_SCALE;
  cairo_move_to(cr, 0, ref_baseline - baseline);
  pango_cairo_show_layout(cr, layout_.get());
  cairo_restore(cr);
}

void finish_stream(context_ptr cr, surface_ptr surf, const char* what) {
  cr.reset();
  cairo_surface_finish(surf.get());
  const cairo_status_t st = cairo_surface_status(surf.get());
  surf.reset();
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(st));
}

cairo_status_t append_to_string(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check(cairo_surface_t* surf, const char* what) {
  const cairo_status_t st = cairo_surface_status(surf);
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(st));
}

void check(cairo_t* cr, const char* what) {
  const cairo_status_t st = cairo_status(cr);
  if (st != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(st));
}

}  // namespace detail

pango_measurer::pango_measurer(const report::styles& s)
    : engine_(std::make_unique<detail::text_engine>(s.mono.family)) {
  for (const report::font* f :
       {&s.body, &s.small, &s.h1, &s.h2, &s.table, &s.table_header, &s.mono, &s.title}) {
    engine_->check_family(f->monospace ? s.mono.family : f->family);
  }
}

pango_measurer::~pango_measurer() = default;

double pango_measurer::width_mm(std::string_view text, const report::font& f) const {
  // The layout asks for the same words many times (wrapping tries every prefix of a line):
  // shaping is the cost, so widths are remembered per font and text.
  std::string key = fmt::format("{}|{}|{}{}{}|", f.family, f.size_pt, f.bold, f.italic, f.monospace);
  key.append(text);
  if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
  const double w = engine_->width_mm(text, f);
  cache_.emplace(std::move(key), w);
  return w;
}

double pango_measurer::line_height_mm(const report::font& f) const {
  return engine_->line_height_mm(f);
}

}  // namespace hstcad::render
