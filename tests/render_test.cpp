// The Cairo/Pango renderer: PDF validity (qpdf, poppler), metadata, page count and text;
// reproducible bytes; PNG size; SVG content; the Pango measurer's metrics and font checks.
#include "render/render.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "report/plot_layout.hpp"

using namespace hstcad;
namespace fs = std::filesystem;

namespace {

/// A figure with two long series, a limit line and a marker.
report::figure sample_figure() {
  report::figure f;
  f.p.title = "Pressure after the step";
  f.p.x = {"time", "s", {}, {}};
  f.p.y = {"pressure", "bar", {}, {}};
  report::series a{"high-pressure line", {}, {}, 0, report::line_style::solid, 1.2};
  report::series b{"low-pressure line", {}, {}, 1, report::line_style::dashed, 1.0};
  for (int i = 0; i < 3000; ++i) {
    const double t = i * 0.001;
    a.x.push_back(t);
    a.y.push_back(200 + 150 * std::exp(-t) * std::sin(8 * t));
    b.x.push_back(t);
    b.y.push_back(20 + 5 * std::cos(5 * t));
  }
  f.p.lines = {a, b};
  f.p.limits = {{380, "relief 380 bar"}};
  f.p.markers = {{0.19, 200 + 150 * std::exp(-0.19) * std::sin(8 * 0.19), "peak", 1}};
  f.caption = "Figure 1: pressures.";
  f.svg_name = "pressure";
  return f;
}

/// Two A4 pages: text, a rect and a line on the first, a figure on the second.
report::laid_out sample_layout(const report::figure& fig, const report::styles& s,
                               const report::text_measurer& m) {
  report::laid_out l;
  report::page p1;
  p1.number = 1;
  p1.section_id = "title";
  p1.items.push_back(report::placed_text{20, 30, 172, "Design dossier", s.title});
  p1.items.push_back(report::placed_text{20, 50, 172, "Hello hstcad render", s.body});
  p1.items.push_back(report::placed_text{20, 60, 172, "pump = \"A10VG28\"", s.mono});
  p1.items.push_back(report::placed_rect{20, 70, 172, 12, 0.93, 0.5});
  p1.items.push_back(report::placed_text{22, 72, 168, "Warning: pressure near the relief setting", s.body});
  p1.items.push_back(report::placed_line{20, 90, 192, 90, 0.8, 0.3});
  report::page p2;
  p2.number = 2;
  p2.section_id = "plots";
  const report::box frame{20, 30, 172, 80};
  p2.items.push_back(report::placed_figure{
      frame, &fig, report::lay_out_plot(fig.p, frame, report::plot_metrics(fig.p, s, m, frame))});
  p2.items.push_back(report::placed_text{20, 112, 172, fig.caption, s.small});
  l.pages = {p1, p2};
  l.outline = {{"Title", 1, 1, 20}, {"Plots", 2, 1, 20}, {"Pressures", 2, 2, 30}};
  return l;
}

report::metadata sample_meta() {
  report::metadata meta;
  meta.title = "HST dossier test";
  meta.author = "hstcad tests";
  meta.subject = "render";
  meta.keywords = "hydrostatic, test";
  meta.date = "2024-03-05";
  return meta;
}

/// A fresh directory under the system temp dir, removed with the object.
struct temp_dir {
  fs::path path;
  temp_dir() {
    static int n = 0;
    path = fs::temp_directory_path() /
           ("hstcad_render_test_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::create_directories(path);
  }
  ~temp_dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path / name, std::ios::binary) << bytes;
  }
  std::string read(const std::string& name) const {
    std::ifstream in(path / name, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
};

/// Runs `cmd` through the shell; returns its exit status.
int run(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

}  // namespace

TEST_CASE("the PDF is valid, reproducible, has two pages, the metadata and the placed text") {
  const report::styles s;
  const render::pango_measurer m(s);
  const report::figure fig = sample_figure();
  const report::laid_out l = sample_layout(fig, s, m);
  const std::string a = render::pdf(l, sample_meta(), s, "0.1.0");
  const std::string b = render::pdf(l, sample_meta(), s, "0.1.0");
  REQUIRE(a.rfind("%PDF-", 0) == 0);
  const bool same_bytes = a == b;  // (not CHECK(a == b): that would print megabytes)
  CHECK(same_bytes);
  CHECK(a.find("/Outlines") != std::string::npos);

  temp_dir d;
  d.write("t.pdf", a);
  const std::string f = (d.path / "t.pdf").string();
  CHECK(run("qpdf --check '" + f + "' > '" + (d.path / "qpdf.txt").string() + "' 2>&1") == 0);
  REQUIRE(run("pdfinfo '" + f + "' > '" + (d.path / "info.txt").string() + "' 2>&1") == 0);
  const std::string info = d.read("info.txt");
  CHECK_THAT(info, Catch::Matches("[\\s\\S]*Pages:\\s+2\\n[\\s\\S]*"));
  CHECK_THAT(info, Catch::Matches("[\\s\\S]*Title:\\s+HST dossier test\\n[\\s\\S]*"));
  CHECK_THAT(info, Catch::Matches("[\\s\\S]*Creator:\\s+hstcad 0\\.1\\.0\\n[\\s\\S]*"));
  CHECK_THAT(info, Catch::Matches("[\\s\\S]*Author:\\s+hstcad tests\\n[\\s\\S]*"));
  CHECK_THAT(info, Catch::Contains("2024"));
  REQUIRE(run("pdftotext '" + f + "' '" + (d.path / "t.txt").string() + "'") == 0);
  const std::string text = d.read("t.txt");
  CHECK_THAT(text, Catch::Contains("Hello hstcad render"));
  CHECK_THAT(text, Catch::Contains("relief 380 bar"));
  CHECK_THAT(text, Catch::Contains("high-pressure line"));
}

TEST_CASE("a page renders as PNG of the page size at the given resolution") {
  const report::styles s;
  const render::pango_measurer m(s);
  const report::figure fig = sample_figure();
  const report::laid_out l = sample_layout(fig, s, m);
  const std::string p = render::png(l, 1, 150, s);
  REQUIRE(p.size() > 24);
  CHECK(p.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  CHECK(p.compare(12, 4, "IHDR") == 0);
  CHECK(be32(p, 16) == 1240);
  CHECK(be32(p, 20) == 1754);
  const bool same_bytes = render::png(l, 1, 150, s) == p;
  CHECK(same_bytes);
  CHECK_THROWS_AS(render::png(l, 2, 150, s), std::out_of_range);
  CHECK_THROWS_AS(render::png(l, 0, 0, s), std::invalid_argument);
}

TEST_CASE("a figure renders as standalone, reproducible SVG with vector paths") {
  const report::styles s;
  const render::pango_measurer m(s);
  const report::figure fig = sample_figure();
  const std::string v = render::svg(fig, 160, 80, s, m);
  CHECK((v.rfind("<?xml", 0) == 0 || v.rfind("<svg", 0) == 0));
  CHECK(v.find("<path") != std::string::npos);
  CHECK(v.find("</svg>") != std::string::npos);
  const bool same_bytes = render::svg(fig, 160, 80, s, m) == v;
  CHECK(same_bytes);
}

TEST_CASE("plot metrics come from the measurer") {
  const report::styles s;
  const render::pango_measurer m(s);
  const report::figure fig = sample_figure();
  const auto tm = report::plot_metrics(fig.p, s, m);
  CHECK(tm.text_h == Approx(m.line_height_mm(s.small)));
  CHECK(tm.legend_w == Approx(m.width_mm("high-pressure line", s.small) + 11));
  REQUIRE(tm.marker_label_w.size() == 1);
  CHECK(tm.marker_label_w[0] == Approx(m.width_mm("peak", s.small)));
  CHECK(tm.tick_label_w >= m.width_mm("400", s.small) - 1e-9);
  report::plot bare = fig.p;
  for (auto& sr : bare.lines) sr.label.clear();
  CHECK(report::plot_metrics(bare, s, m).legend_w == 0);
}

TEST_CASE("the Pango measurer scales with the text and the size, and rejects unknown families") {
  const report::styles s;
  const render::pango_measurer m(s);
  report::font f{"DejaVu Sans", 10};
  CHECK(m.width_mm("MMMM", f) > m.width_mm("iiii", f));
  CHECK(m.width_mm("", f) == 0);
  report::font f2 = f;
  f2.size_pt = 20;
  CHECK(m.width_mm("Hydrostatic transmission", f2) / m.width_mm("Hydrostatic transmission", f) ==
        Approx(2).epsilon(0.02));
  const double size_mm = f.size_pt * 25.4 / 72;
  CHECK(m.line_height_mm(f) / size_mm >= 1.1);
  CHECK(m.line_height_mm(f) / size_mm <= 1.4);
  CHECK(m.line_height_mm(f2) / m.line_height_mm(f) == Approx(2).epsilon(0.02));
  // Monospace uses the styles' mono family: all glyphs equally wide.
  report::font mono{"DejaVu Sans", 10, false, false, true};
  CHECK(m.width_mm("iiii", mono) == Approx(m.width_mm("MMMM", mono)));
  report::font bold = f;
  bold.bold = true;
  CHECK(m.width_mm("MMMM", bold) > m.width_mm("MMMM", f));

  report::font unknown{"NoSuchFamily Xyz", 10};
  CHECK_THROWS_WITH(m.width_mm("x", unknown), Catch::Contains("NoSuchFamily Xyz"));
  CHECK_THROWS_WITH(m.line_height_mm(unknown), Catch::Contains("NoSuchFamily Xyz"));
  report::styles bad;
  bad.mono.family = "Nonexistent Mono 42";
  CHECK_THROWS_WITH(render::pango_measurer(bad), Catch::Contains("Nonexistent Mono 42"));
}
