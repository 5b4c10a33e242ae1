// Pages to PDF and PNG.
#include "render/render.hpp"

#include <cairo-pdf.h>
#include <fmt/format.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/memory.hpp"
#include "render/detail.hpp"

namespace hstcad::render {

namespace {

using namespace detail;

void draw_page(cairo_t* cr, text_engine& te, const report::page& pg, const report::styles& s) {
  for (const auto& it : pg.items) {
    std::visit(
        [&](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, report::placed_text>) {
            cairo_set_source_rgb(cr, 0, 0, 0);
            te.draw(cr, x.x, x.y, x.text, x.f);
          } else if constexpr (std::is_same_v<T, report::placed_rect>) {
            cairo_rectangle(cr, x.x, x.y, x.w, x.h);
            if (x.grey >= 0) {
              const double g = std::min(x.grey, 1.0);
              cairo_set_source_rgb(cr, g, g, g);
              cairo_fill_preserve(cr);
            }
            if (x.stroke_pt > 0) {
              cairo_set_source_rgb(cr, 0, 0, 0);
              cairo_set_line_width(cr, x.stroke_pt * mm_per_pt);
              cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
              cairo_stroke(cr);
            }
            cairo_new_path(cr);
          } else if constexpr (std::is_same_v<T, report::placed_line>) {
            const double g = std::clamp(x.grey, 0.0, 1.0);
            cairo_set_source_rgb(cr, g, g, g);
            cairo_set_line_width(cr, x.width_pt * mm_per_pt);
            cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
            cairo_move_to(cr, x.x1, x.y1);
            cairo_line_to(cr, x.x2, x.y2);
            cairo_stroke(cr);
          } else if constexpr (std::is_same_v<T, report::placed_figure>) {
            draw_plot(cr, te, x.fig ? &x.fig->p : nullptr, x.geo, s);
          }
        },
        it);
  }
}

/// "YYYY-MM-DDT00:00:00Z" from an ISO date (anything after the date is ignored); the epoch if
/// `date` does not start with one. Never the clock: Cairo would otherwise stamp the current time.
std::string pdf_date(const std::string& date) {
  bool ok = date.size() >= 10 && date[4] == '-' && date[7] == '-';
  for (std::size_t i : {0, 1, 2, 3, 5, 6, 8, 9}) ok = ok && std::isdigit(static_cast<unsigned char>(date[i]));
  return (ok ? date.substr(0, 10) : std::string("1970-01-01")) + "T00:00:00Z";
}

}  // namespace

std::string pdf(const report::laid_out& l, const report::metadata& meta, const report::styles& s,
                const std::string& creator) {
  const auto& g = l.geometry;
  std::string out;
  surface_ptr owned_surf(cairo_pdf_surface_create_for_stream(append_to_string, &out, g.width_mm * pt_per_mm,
                                                             g.height_mm * pt_per_mm));
  context_ptr owned_cr(cairo_create(owned_surf.get()));
  cairo_surface_t* surf = owned_surf.get();
  cairo_t* cr = owned_cr.get();
  {  // the text engine goes before the context and the surface it drew on
    check(surf, "pdf");
    const std::string date = pdf_date(meta.date);
    const std::string who = creator.rfind("hstcad", 0) == 0 ? creator : "hstcad " + creator;
    cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_TITLE, meta.title.c_str());
    cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_AUTHOR, meta.author.c_str());
    cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_SUBJECT, meta.subject.c_str());
    cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_KEYWORDS, meta.keywords.c_str());
    cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_CREATOR, who.c_str());
    cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_CREATE_DATE, date.c_str());
    cairo_pdf_surface_set_metadata(surf, CAIRO_PDF_METADATA_MOD_DATE, date.c_str());

    text_engine te(s.mono.family);
    for (const auto& pg : l.pages) {
      cairo_save(cr);
      cairo_scale(cr, pt_per_mm, pt_per_mm);
      draw_page(cr, te, pg, s);
      cairo_restore(cr);
      cairo_show_page(cr);
      check(cr, "pdf");
    }

    // Outline: level-1 entries at the root, deeper ones under the last entry one level up.
    std::vector<int> parents;  // parents[k] = id of the last entry at level k + 1
    const int n_pages = std::max<int>(1, static_cast<int>(l.pages.size()));
    for (const auto& e : l.outline) {
      const int level = std::max(1, e.level);
      const int depth = std::min<int>(level - 1, static_cast<int>(parents.size()));
      const int parent = depth == 0 ? CAIRO_PDF_OUTLINE_ROOT : parents[static_cast<std::size_t>(depth - 1)];
      const std::string dest = fmt::format("page={} pos=[0 {:.2f}]", std::clamp(e.page, 1, n_pages),
                                           std::max(0.0, e.y_mm) * pt_per_mm);
      const int id = cairo_pdf_surface_add_outline(
          surf, parent, e.title.c_str(), dest.c_str(),
          level == 1 ? CAIRO_PDF_OUTLINE_FLAG_OPEN : static_cast<cairo_pdf_outline_flags_t>(0));
      parents.resize(static_cast<std::size_t>(depth));
      parents.push_back(id);
    }
    check(cr, "pdf");
  }
  finish_stream(std::move(owned_cr), std::move(owned_surf), "pdf");
  return out;
}

namespace {

void png_append(png_structp p, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
}
void png_flush(png_structp) {}
[[noreturn]] void png_fail(png_structp, png_const_charp msg) {
  throw std::runtime_error(std::string("png: ") + msg);
}
void png_warn(png_structp, png_const_charp) {}

/// libpng's write struct and its info struct, destroyed together (png_destroy_write_struct).
class png_writer {
 public:
  png_writer() : png_(png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_fail, png_warn)) {
    if (!png_) throw std::runtime_error("png: cannot create the encoder");
    info_ = png_create_info_struct(png_);
    if (!info_) {
      png_destroy_write_struct(&png_, nullptr);
      throw std::runtime_error("png: cannot create the encoder");
    }
  }
  ~png_writer() { png_destroy_write_struct(&png_, &info_); }
  png_writer(const png_writer&) = delete;
  png_writer& operator=(const png_writer&) = delete;

  png_structp png() const { return png_; }
  png_infop info() const { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

/// Encodes an RGB24 image surface as an 8-bit RGB (or, without colour, grey) PNG. libpng directly rather than
/// cairo_surface_write_to_png: a document page is mostly white, and zlib's run-length strategy
/// without row filters encodes it several times faster than the default, for somewhat larger files.
std::string encode_png(cairo_surface_t* surf) {
  const int w = cairo_image_surface_get_width(surf), h = cairo_image_surface_get_height(surf);
  const int stride = cairo_image_surface_get_stride(surf);
  const unsigned char* data = cairo_image_surface_get_data(surf);
  std::string out;
  const png_writer writer;
  png_structp png = writer.png();
  png_infop info = writer.info();
  std::vector<unsigned char> row(static_cast<std::size_t>(w) * 3);
  // About what a page compresses to at most (a colour page of plots, 0.6 MB at 150 dpi): one
  // allocation instead of a dozen growing copies.
  out.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) / 4);
  png_set_write_fn(png, &out, png_append, png_flush);
  // A page without colour (text and tables; only plots have colour) is written as 8-bit grey:
  // a third of the bytes to compress, and the same picture.
  // A row is grey when every pixel has r = g = b, that is when (p ^ p >> 8) & 0xFFFF, whose bytes
  // are r ^ g and g ^ b, is 0 for all of them: or-ed over the row without a branch, which the
  // compiler vectorises (the check scans every pixel of a grey page).
  bool grey = true;
  for (int y = 0; y < h && grey; ++y) {
    const auto* px = reinterpret_cast<const uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    uint32_t differ = 0;
    for (int x = 0; x < w; ++x) differ |= (px[x] ^ (px[x] >> 8)) & 0xFFFFu;
    grey = differ == 0;
  }
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8,
               grey ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 1);
  png_set_compression_strategy(png, Z_RLE);  // runs of white: RLE is as small as deflate and faster
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) {
    // RGB24 pixels are native-endian 32-bit words 0x00RRGGBB.
    const auto* px = reinterpret_cast<const uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    if (grey) {
      for (int x = 0; x < w; ++x) row[x] = static_cast<unsigned char>(px[x]);
    } else {
      for (int x = 0; x < w; ++x) {
        const std::size_t at = 3 * static_cast<std::size_t>(x);
        row[at] = static_cast<unsigned char>(px[x] >> 16);
        row[at + 1] = static_cast<unsigned char>(px[x] >> 8);
        row[at + 2] = static_cast<unsigned char>(px[x]);
      }
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  return out;
}

}  // namespace

std::string png(const report::laid_out& l, std::size_t page_index, double dpi, const report::styles& s) {
  if (page_index >= l.pages.size())
    throw std::out_of_range(fmt::format("png: page {} of {} does not exist", page_index + 1, l.pages.size()));
  if (!(dpi > 0) || !std::isfinite(dpi)) throw std::invalid_argument("png: dpi must be positive");
  const double px_per_mm = dpi / 25.4;
  const int w = static_cast<int>(std::lround(l.geometry.width_mm * px_per_mm));
  const int h = static_cast<int>(std::lround(l.geometry.height_mm * px_per_mm));
  if (w <= 0 || h <= 0 || w > 32767 || h > 32767) throw std::invalid_argument("png: page size out of range");
  // One raster per thread, reused from page to page: a fresh 9 MB surface per page costs more in
  // page faults than drawing the page does. Its pixels are ours, in huge pages where the kernel
  // gives them (a 4 KiB first touch costs several µs on this kind of machine).
  struct raster {
    std::string pixels;
    surface_ptr surf;
  };
  thread_local raster cache;
  if (!cache.surf || cairo_image_surface_get_width(cache.surf.get()) != w ||
      cairo_image_surface_get_height(cache.surf.get()) != h) {
    cache.surf.reset();
    const int stride = cairo_format_stride_for_width(CAIRO_FORMAT_RGB24, w);
    cache.pixels.clear();
    cache.pixels.shrink_to_fit();
    const std::size_t bytes = static_cast<std::size_t>(stride) * static_cast<std::size_t>(h);
    reserve_large(cache.pixels, bytes);
    cache.pixels.resize(bytes);  // touched here, after the advice; the page is painted white below
    // cairo wants 4-byte aligned rows; operator new's blocks are 16-byte aligned.
    cache.surf.reset(cairo_image_surface_create_for_data(
        reinterpret_cast<unsigned char*>(cache.pixels.data()), CAIRO_FORMAT_RGB24, w, h, stride));
  }
  const surface_ptr owned_surf(cairo_surface_reference(cache.surf.get()));
  const context_ptr owned_cr(cairo_create(owned_surf.get()));
  cairo_surface_t* surf = owned_surf.get();
  cairo_t* cr = owned_cr.get();
  std::string out;
  {  // the text engine goes before the context and the surface it drew on
    check(surf, "png");
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_GRAY);
    cairo_scale(cr, px_per_mm, px_per_mm);
    text_engine te(s.mono.family);
    draw_page(cr, te, l.pages[page_index], s);
    check(cr, "png");
    cairo_surface_flush(surf);
    out = encode_png(surf);
  }
  return out;
}

}  // namespace hstcad::render
