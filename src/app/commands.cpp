#include "app/commands.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <functional>
#include <future>
#include <iostream>
#include <memory>
#include <ostream>
#include <thread>
#include <utility>

#include "app/output.hpp"
#include "app/results.hpp"
#include "app/summary.hpp"
#include "core/memory.hpp"
#include "core/parallel.hpp"
#include "core/sha256.hpp"
#include "core/strings.hpp"
#include "core/version.hpp"
#include "render/render.hpp"
#include "report/assemble.hpp"
#include "review/dynamics_review.hpp"
#include "units/units.hpp"

namespace hstcad::app {

namespace {

/// Where the data bundled with hstcad is: `<the executable's folder>/share/hstcad/<what>` in a
/// build tree (CMake links it to the source tree's folder), `<the executable's
/// folder>/../share/hstcad/<what>` once installed (cmake --install, the .deb). Canonical, so that
/// a build tree's outputs name the source tree's files. Neither there: the installed path, which
/// the reader then names as missing.
std::string bundled(const char* what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path dir = ec ? fs::current_path(ec) : exe.parent_path();
  const fs::path build_tree = dir / "share" / "hstcad" / what;
  const fs::path installed = (dir / ".." / "share" / "hstcad" / what).lexically_normal();
  for (const fs::path& p : {build_tree, installed})
    if (fs::is_directory(p, ec))
      if (const fs::path c = fs::canonical(p, ec); !ec) return c.string();
  return installed.string();
}

}  // namespace

std::string default_catalogues() {
  if (const char* env = std::getenv("HSTCAD_CATALOGUES"); env && *env) return env;
  return bundled("catalogues");
}

std::string default_templates() {
  if (const char* env = std::getenv("HSTCAD_TEMPLATES"); env && *env) return env;
  return bundled("templates");
}

std::string json_text(const nlohmann::ordered_json& j) {
  // Text from the inputs (a path, a catalogue cell) is checked to be UTF-8 where it is read; a
  // byte that is not is written as U+FFFD rather than ending the run.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

/// The dossier's date, reproducibly: the case's, the template's, SOURCE_DATE_EPOCH, the clock
/// only when asked, else "undated".
std::string dossier_date(const case_file& c, const report::dossier_template& t, bool today) {
  if (!c.date.empty()) return c.date;
  if (!t.title.date.empty()) return t.title.date;
  std::optional<std::time_t> when;
  if (const char* e = std::getenv("SOURCE_DATE_EPOCH"); e && *e) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(e, &end, 10);
    // At most the last second of 9999-12-31 (253402300799 s): a four-digit year, as an ISO date has.
    if (*end != '\0' || v < 0 || errno == ERANGE || v > 253402300799LL)
      throw_input({"environment", 0, 0}, "SOURCE_DATE_EPOCH", printable(e),
                  "expected a whole number of seconds since 1970, at most 253402300799 (9999-12-31)");
    when = static_cast<std::time_t>(v);
  } else if (today) {
    when = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  }
  if (!when) return "undated";
  std::tm tm{};
  gmtime_r(&*when, &tm);
  return fmt::format("{:04d}-{:02d}-{:02d}", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday);
}

report::dossier_template template_for(const case_file& c, const dossier_options& o) {
  check_utf8_path("--template", o.template_path);
  report::dossier_template tpl = report::read_template(o.templates_dir + "/default.toml", o.template_path);
  if (o.png_dpi) tpl.png_dpi = *o.png_dpi;
  // The case's title block over the template's.
  for (const auto& [from, to] :
       {std::pair{&c.project, &tpl.title.project}, std::pair{&c.designer, &tpl.title.designer},
        std::pair{&c.checker, &tpl.title.checker}, std::pair{&c.revision, &tpl.title.revision}})
    if (!from->empty()) *to = *from;
  return tpl;
}

dossier_case compute_case(const dossier_options& o) {
  return complete_case(compute_design(o), o);
}

dossier_case complete_case(design_run r, const dossier_options& o) {
  dossier_case k;
  k.r = std::move(r);
  const auto& c = k.r.input;
  if (c.dynamics.present && c.actuator == actuator_kind::motor && c.circuit == circuit_kind::closed) {
    k.dyn = dynamics::run_dynamics(c, k.r.d, k.r.losses, std::nullopt, o.default_duration, o.case_threads);
    for (auto& f : review::review_dynamics(*k.dyn)) k.r.findings.push_back(std::move(f));
  }
  k.tpl = template_for(c, o);
  k.date = dossier_date(c, k.tpl, o.date_today);
  k.case_sha256 = sha256_hex(c.text);
  // The fingerprints of the bytes parsed, taken as each file was read: a file changed since
  // cannot give the fingerprint of another text than the one the dossier was made from.
  // The thesis's layouts choose from the first seven families only, and list those (issue 20).
  const std::size_t families = k.r.d.charge ? k.r.lib.files.size() : catalogue::thesis_families;
  for (std::size_t i = 0; i < k.r.lib.files.size() && i < families; ++i)
    k.catalogue_sha256.emplace_back(k.r.lib.files[i], k.r.lib.file_sha256[i]);
  if (!o.template_path.empty()) k.template_sha256 = k.tpl.file_sha256.back();
  return k;
}

report::dossier_input input_of(const dossier_case& k) {
  report::dossier_input in;
  in.input = &k.r.input;
  in.lib = &k.r.lib;
  in.d = &k.r.d;
  in.losses = &k.r.losses;
  in.sweep = &k.r.sweep;
  in.findings = &k.r.findings;
  in.dyn = k.dyn ? &*k.dyn : nullptr;
  in.tool_version = version();
  in.date = k.date;
  in.case_sha256 = k.case_sha256;
  in.catalogue_sha256 = k.catalogue_sha256;
  in.template_sha256 = k.template_sha256;
  return in;
}

std::size_t render_document(const report::document& doc, const report::dossier_template& tpl,
                            unsigned threads, std::vector<output_file>& files) {
  // The address space kept for this from before the runs is given back (keep_for_rendering).
  release_for_rendering();
  // A font fontconfig does not have is a template problem, reported as such.
  std::optional<render::pango_measurer> m_holder;
  try {
    m_holder.emplace(tpl.style);
  } catch (const std::runtime_error& e) {
    throw_input({tpl.files.back(), 0, 0}, "fonts", "", e.what());
  }
  const render::pango_measurer& m = *m_holder;
  const report::laid_out lo = report::lay_out(doc, tpl.page, tpl.style, m);
  // Fonts and margins at the extremes of their ranges can push the header above the page or the
  // body into the footer: such a template is refused, not printed.
  if (const auto bad = report::outside_page(lo, tpl.style, m); !bad.empty())
    throw_input(
        {tpl.files.back(), 0, 0}, "", "",
        fmt::format("with this template's fonts and margins, {} words or boxes of the dossier fall outside "
                    "the page or the text area (first: {}); choose smaller fonts or other margins",
                    bad.size(), bad.front()));
  // A hostile case or catalogue cannot make a dossier of thousands of pages: refused before rendering.
  if (lo.pages.size() > max_dossier_pages)
    throw_input({doc.meta.case_name.empty() ? std::string("dossier") : doc.meta.case_name, 0, 0}, "", "",
                fmt::format("the dossier would have {} pages; a dossier has at most {} pages (its candidate "
                            "tables list every row of the catalogues)",
                            lo.pages.size(), max_dossier_pages));
  // Rendering is the cost (shaping text, rasterising and compressing PNG pages): the PDF, each
  // PNG page and each SVG figure is an independent task, run on the machine's cores. Each worker
  // has its own Pango measurer (Pango's font map is per thread); the output order is fixed, so the
  // files do not depend on the scheduling.
  using task = std::function<std::string(const render::pango_measurer&)>;
  std::vector<std::pair<std::string, task>> tasks;
  tasks.emplace_back("dossier.pdf", [&](const render::pango_measurer&) {
    return render::pdf(lo, doc.meta, tpl.style, version());
  });
  for (std::size_t i = 0; i < lo.pages.size(); ++i)
    tasks.emplace_back(fmt::format("page-{:02d}.png", i + 1), [&, i](const render::pango_measurer&) {
      return render::png(lo, i, tpl.png_dpi, tpl.style);
    });
  for (const auto& sec : doc.sections)
    for (const auto& b : sec.blocks)
      if (const auto* fig = std::get_if<report::figure>(&b))
        tasks.emplace_back("figures/" + fig->svg_name + ".svg", [&, fig](const render::pango_measurer& wm) {
          return render::svg(*fig, tpl.svg_w_mm, tpl.svg_h_mm, tpl.style, wm);
        });
  std::vector<std::string> results(tasks.size());
  const unsigned n_threads = render_threads(threads);
  run_parallel(
      tasks.size(), n_threads, [&] { return std::make_unique<render::pango_measurer>(tpl.style); },
      [&](const std::unique_ptr<render::pango_measurer>& wm, std::size_t k) {
        results[k] = tasks[k].second(*wm);
      });
  for (std::size_t k = 0; k < tasks.size(); ++k) files.push_back({tasks[k].first, std::move(results[k])});
  return lo.pages.size();
}

dossier_files compute_dossier(const dossier_options& o) {
  return dossier_of(std::make_shared<const dossier_case>(compute_case(o)), o.case_threads);
}

dossier_files dossier_of(std::shared_ptr<const dossier_case> k, unsigned case_threads) {
  // The data files (results.json and the CSVs: transients.csv is tens of MB) do not depend on the
  // document: with more than one render thread they are formatted on a thread of their own while
  // this one assembles and lays out the document, which is single-threaded work. At one render
  // thread (a batch's cases, each on one core) everything runs here, one thing after another.
  // A long case's transients.csv is streamed to its file instead (streamed_transients_bytes).
  const bool stream = k->dyn && transients_bytes_estimate(*k->dyn) > streamed_transients_bytes;
  const auto data_files = [&k, stream] {
    std::vector<output_file> f;
    f.push_back({"results.json", json_text(results_json(k->r, k->dyn ? &*k->dyn : nullptr))});
    f.push_back({"losses.csv", losses_csv(k->r)});
    if (k->dyn) {
      if (stream)
        f.push_back({"transients.csv", [k](const byte_sink& sink) { transients_csv(*k->dyn, sink); }});
      else
        f.push_back({"transients.csv", transients_csv(*k->dyn)});
      f.push_back({"frequency_response.csv", frequency_response_csv(*k->dyn)});
      if (!k->dyn->cycles.empty()) f.push_back({"cycles.csv", cycles_csv(*k->dyn)});
      if (k->dyn->large_signal.params.prime_mover.active())
        f.push_back({"prime_mover.csv", prime_mover_csv(*k->dyn)});
      if (k->dyn->thermal.made()) f.push_back({"thermal.csv", thermal_csv(*k->dyn)});
    }
    return f;
  };
  std::future<std::vector<output_file>> data;
  if (case_threads != 1) data = std::async(std::launch::async, data_files);
  const report::document doc = report::assemble(input_of(*k), k->tpl);
  dossier_files out;
  out.case_name = k->r.input.name;
  std::vector<output_file> rendered;
  out.pages = render_document(doc, k->tpl, case_threads, rendered);
  out.files = data.valid() ? data.get() : data_files();
  for (auto& f : rendered) out.files.push_back(std::move(f));
  return out;
}

void write_dossier(const std::string& out_root, const dossier_files& d, std::ostream& out) {
  const std::string dir = (std::filesystem::path(out_root) / d.case_name).string();
  if (const std::string warning = replace_directory(out_root, d.case_name, d.files); !warning.empty())
    std::cerr << "hstcad: warning: " << warning << '\n';
  out << "wrote " << printable(dir) << "/dossier.pdf (" << d.pages << " pages), " << d.pages << " PNG pages, "
      << d.files.size() - d.pages - 1 << " more files\n";
}

void run_dossier(const dossier_options& o, std::ostream& out) {
  write_dossier(o.out, compute_dossier(o), out);
}

void check_case_name(const std::string& case_path) {
  const std::string name = std::filesystem::path(case_path).stem().string();
  if (const std::string why = why_not_plain_name(name); !why.empty())
    throw_input(
        {case_path, 0, 0}, "", "",
        fmt::format("the case's name \"{}\" (the file name without .toml) names its folder under --out; {}",
                    printable(name), why));
}

void check_utf8_path(const std::string& option, const std::string& path) {
  if (first_invalid_utf8(path) != std::string::npos)
    throw_input({"command line", 0, 0}, option, "\"" + printable(path) + "\"",
                "the path is not valid UTF-8; hstcad writes the paths of its inputs into results.json and "
                "the dossier");
}

void check_out_root(const std::string& out) {
  if (out.empty()) throw_input({"command line", 0, 0}, "--out", "\"\"", "the output root must name a folder");
}

design_run compute_design(const design_options& o) {
  check_out_root(o.out);
  check_utf8_path("case file", o.case_path);
  check_utf8_path("--catalogues", o.catalogues);
  check_case_name(o.case_path);
  case_file c = read_case(o.case_path);
  if (o.sweep) c.sweep = parse_viscosity_sweep(*o.sweep, {"command line", 0, 0}, "--viscosity-sweep");
  return design_case(std::move(c), catalogue::load_library(o.catalogues));
}

design_run design_case(case_file c, catalogue::library lib) {
  design_run r;
  r.input = std::move(c);
  r.lib = std::move(lib);
  r.d = design::select(r.input, r.lib);
  r.losses = losses::tabulate(r.input, r.d, r.input.oil.nu);
  if (r.input.sweep) r.sweep = losses::sweep(r.input, r.d, *r.input.sweep);
  r.findings = review::review(r.input, r.d, r.losses);
  return r;
}

simulate_run compute_simulation(const simulate_options& o) {
  simulate_run r;
  r.design = compute_design(o);
  std::optional<double> step;
  if (o.step) {
    try {
      step = units::parse_quantity(*o.step, units::dim::time).si;
    } catch (const units::parse_error& e) {
      throw_input({"command line", 0, 0}, "--step", "\"" + *o.step + "\"", e.what());
    }
    if (!(*step >= 1e-6) || *step > 1)
      throw_input({"command line", 0, 0}, "--step", "\"" + *o.step + "\"", "must lie in [1 us, 1 s]");
  }
  const auto& d = r.design;
  if (d.input.actuator != actuator_kind::motor || d.input.circuit != circuit_kind::closed)
    throw_input({d.input.path, 0, 0}, "case.circuit", "",
                "the dynamic model (ch. IV) is of a closed-circuit HST with a motor; this case has none");
  std::optional<dynamics::step_override> override_step;
  if (step) override_step = dynamics::step_override{*step, "--step", "command line"};
  r.dyn = dynamics::run_dynamics(d.input, d.d, d.losses, override_step);
  for (auto& f : review::review_dynamics(r.dyn)) r.design.findings.push_back(std::move(f));
  return r;
}

void run_simulate(const simulate_options& o, std::ostream& out) {
  const simulate_run r = compute_simulation(o);
  const std::string dir = (std::filesystem::path(o.out) / r.design.input.name).string();
  std::vector<output_file> files = {
      {"results.json", json_text(results_json(r.design, &r.dyn))},
      {"losses.csv", losses_csv(r.design)},
      // streamed from the runs as it is written: never held whole (issue 25)
      {"transients.csv", [&r](const byte_sink& sink) { transients_csv(r.dyn, sink); }},
      {"frequency_response.csv", frequency_response_csv(r.dyn)}};
  if (!r.dyn.cycles.empty()) files.push_back({"cycles.csv", cycles_csv(r.dyn)});
  if (r.dyn.large_signal.params.prime_mover.active())
    files.push_back({"prime_mover.csv", prime_mover_csv(r.dyn)});
  if (r.dyn.thermal.made()) files.push_back({"thermal.csv", thermal_csv(r.dyn)});
  write_atomically(o.out, r.design.input.name, files);
  out << printable(dynamics_summary(r.dyn));  // catalogue ids and titles may hold ESC, BEL
  if (!r.design.findings.empty()) {
    out << "\nFindings\n";
    for (const auto& f : r.design.findings)
      out << printable(fmt::format("  {:<8} {}\n", review::to_string(f.level), f.text()));
  }
  std::string written = "results.json, losses.csv, transients.csv";
  for (std::size_t i = 4; i < files.size(); ++i) written += ", " + files[i - 1].name;
  out << "\nwrote " << dir << "/" << written << " and " << files.back().name << "\n";
}

void run_design(const design_options& o, std::ostream& out) {
  const design_run r = compute_design(o);
  const std::string dir = (std::filesystem::path(o.out) / r.input.name).string();
  write_atomically(o.out, r.input.name,
                   {{"results.json", json_text(results_json(r))}, {"losses.csv", losses_csv(r)}});
  out << printable(design_summary(r));  // catalogue ids and titles may hold ESC, BEL
  out << "\nwrote " << dir << "/results.json and " << dir << "/losses.csv\n";
}

}  // namespace hstcad::app
