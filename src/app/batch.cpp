#include "app/batch.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <sstream>
#include <thread>

#include "app/output.hpp"
#include "casefile/case_file.hpp"
#include "catalogue/catalogue.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/sha256.hpp"
#include "core/strings.hpp"
#include "core/version.hpp"
#include "render/render.hpp"
#include "report/layout.hpp"
#include "units/display.hpp"

namespace hstcad::app {

namespace fs = std::filesystem;

namespace {

/// The bytes of a regular file of at most 64 MiB, else "" (and `ok` false). Never blocks: a FIFO or
/// a device reads as nothing, and an input that is not a regular file is refused later by its
/// reader, with its name. Without `follow` a link reads as nothing too: the files of the output
/// tree (inputs.sha256, results.json) are read so, where a link may have been planted.
std::string slurp(const std::string& path, bool follow = false, bool* ok = nullptr) {
  auto r = read_regular_file(AT_FDCWD, path, std::uintmax_t{64} << 20, follow);
  if (ok) *ok = r.refused == read_refusal::none;
  return std::move(r.text);
}

constexpr const char* hash_file = "inputs.sha256";

/// The runs of results.json's `runs` array (/dynamics/runs, or /dynamics/large_signal/runs) as
/// dynamics::largest_relief_energy sees them: those with a relief energy; with `limits`, a run
/// that lists a crossed limit is beyond them (and left out, named, when it has its name and
/// model).
std::vector<dynamics::run_relief_energy> recorded_relief_energies(const nlohmann::json& runs, bool limits) {
  std::vector<dynamics::run_relief_energy> out;
  for (const auto& run : runs) {
    if (!run.contains("relief_energy_j") || !run["relief_energy_j"].is_number()) continue;
    const bool within = !limits || !run.contains("limits") || run["limits"].empty();
    const auto model = run.contains("model") && run["model"].is_string()
                           ? dynamics::model_kind_of(run["model"].get<std::string>())
                           : std::nullopt;
    const bool named = run.contains("name") && run["name"].is_string() && model;
    if (!within && !named) continue;
    out.push_back({named ? run["name"].get<std::string>() : "",
                   model.value_or(dynamics::model_kind::uncompensated), run["relief_energy_j"].get<double>(),
                   within});
  }
  return out;
}

}  // namespace

std::vector<std::string> collect_cases(const std::vector<std::string>& inputs) {
  std::vector<std::string> out;
  problem_list p;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in, ec))
        if (e.is_regular_file() && e.path().extension() == ".toml") found.push_back(e.path().string());
      std::sort(found.begin(), found.end());
      if (found.empty()) p.add({in, 0, 0}, "", "", "the directory holds no case files (*.toml)");
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::exists(in, ec)) {
      out.push_back(in);
    } else {
      p.add({in, 0, 0}, "", "", "no such case file or directory");
    }
  }
  std::map<std::string, std::string> names;
  for (const auto& c : out) {
    const std::string stem = fs::path(c).stem().string();
    if (const std::string why = why_not_plain_name(stem); !why.empty()) {
      p.add(
          {c, 0, 0}, "", "",
          fmt::format("the case's name \"{}\" (the file name without .toml) names its folder under --out; {}",
                      printable(stem), why));
      continue;
    }
    if (auto [it, fresh] = names.emplace(stem, c); !fresh)
      p.add({c, 0, 0}, "", "",
            fmt::format("two cases named \"{}\" ({} too): out/{}/ cannot hold both", stem, it->second, stem));
  }
  p.throw_if_any();
  return out;
}

std::string inputs_hash(const std::string& case_path, const dossier_options& o) {
  std::string all = tool_and_version() + "\n";
  // The content each input resolves to: the user's own links to a case, a catalogue or a
  // template are followed (issue 25: a link hashed as empty kept an old dossier after its target
  // changed). What cannot be read hashes as such, never as an empty file, so the case renders
  // again and fails with the reason.
  const auto add = [&](const std::string& path) {
    bool ok = false;
    const std::string text = slurp(path, true, &ok);
    all += "== " + fs::path(path).filename().string() + "\n" + (ok ? text : std::string("\0unreadable", 11)) +
           "\n";
  };
  add(case_path);
  // A thesis-layout case reads only the thesis's seven families, so its hash (and inputs.sha256)
  // stays what it was before the charged loop's families were added (issue 20); a case that does
  // not read is hashed with every family, and fails in the run itself.
  bool charged = true;
  std::vector<std::string> cycle_files;  // a duty cycle's CSV is an input too (issue 23)
  try {
    const case_file c = read_case(case_path);
    charged = c.circuit == circuit_kind::closed && c.loop == loop_layout::charged;
    for (const auto& cy : c.dynamics.cycles)
      if (!cy.file.empty())
        cycle_files.push_back(fs::path(cy.file).is_absolute()
                                  ? cy.file
                                  : (fs::path(case_path).parent_path() / cy.file).string());
  } catch (const input_error&) {
  }
  for (const auto& f : cycle_files) add(f);
  const auto& families = catalogue::family_names();
  for (std::size_t i = 0; i < families.size() && (charged || i < catalogue::thesis_families); ++i)
    add((fs::path(o.catalogues) / (families[i] + ".csv")).string());
  add(o.templates_dir + "/default.toml");
  if (!o.template_path.empty()) add(o.template_path);
  all += fmt::format("png_dpi {}\n", o.png_dpi ? *o.png_dpi : 0.0);
  // The dossier's date may come from the environment or the clock (dossier_date).
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  all += fmt::format("SOURCE_DATE_EPOCH {}\ndate_today {}\n", epoch ? epoch : "", o.date_today);
  return sha256_hex(all);
}

namespace {

/// The index of one case, read back from its results.json (written now or by an earlier run): the
/// row of index.csv (SI, every number in its shortest exact form, the whole message of a failure)
/// and the row of index.pdf (rounded for reading, the message's first line).
struct index_rows {
  std::vector<std::string> csv, pdf;
};

index_rows index_row(const batch_entry& e, const std::string& out_dir) {
  index_rows rows;
  rows.csv = {e.name, e.status};
  rows.pdf = {e.name, e.status};
  const fs::path results = fs::path(out_dir) / e.name / "results.json";
  nlohmann::json j;
  if (e.status != "failed") {
    try {
      j = nlohmann::json::parse(slurp(results.string()));
    } catch (const std::exception&) {
      j = nullptr;
    }
  }
  const auto value = [&](const char* ptr) -> std::optional<double> {
    if (!j.is_object()) return std::nullopt;
    const auto p = nlohmann::json::json_pointer(ptr);
    if (!j.contains(p) || !j[p].is_number()) return std::nullopt;
    return j[p].get<double>();
  };
  const auto num = [&](std::optional<double> v, double scale, int decimals) {
    rows.csv.push_back(v ? fmt::format("{}", *v) : "");
    rows.pdf.push_back(v ? fmt::format("{:.{}f}", *v / scale, decimals) : "");
  };
  const auto text = [&](const char* ptr) {
    const auto p = nlohmann::json::json_pointer(ptr);
    const std::string t = j.is_object() && j.contains(p) && j[p].is_string() ? j[p].get<std::string>() : "";
    rows.csv.push_back(t);
    rows.pdf.push_back(t);
  };
  text("/case/circuit");
  text("/design/actuator/id");
  text("/design/pump/id");
  num(value("/losses/pump_pressure_pa"), units::display::bar.scale, 2);
  num(value("/losses/relief_setting_pa"), units::display::bar.scale, 2);
  num(value("/losses/shaft_power_w"), units::display::kW.scale, 2);
  num(value("/dynamics/models/uncompensated/damping_ratio"), 1, 3);
  num(value("/dynamics/models/compensated/damping_ratio"), 1, 3);
  std::optional<double> worst, energy;
  std::string excluded;  // the linear runs beyond their limits, left out of the energy
  if (j.is_object() && j.contains("dynamics")) {
    // The worst overshoot as the dynamics stage defines it: the speed after the current steps,
    // on both models, settled runs only (dynamics_result::worst_overshoot).
    worst = value("/dynamics/worst_overshoot_pct/both");
    // The linear runs within the model's limits only: beyond them the response, and so its relief
    // energy, is not physical (docs/results.md#indexcsv).
    // The figure as the dynamics stage defines it (dynamics::largest_relief_energy), from the runs
    // as results.json records them; the runs left out named (issue 22). 0 when none counts.
    energy = dynamics::largest_relief_energy(recorded_relief_energies(j["dynamics"]["runs"], true), &excluded)
                 .value_or(0.0);
  }
  // The large-signal runs: the largest relief energy and the number that go beyond a rating.
  std::optional<double> energy_ls, beyond;
  if (j.is_object() && j.contains(nlohmann::json::json_pointer("/dynamics/large_signal/runs"))) {
    const auto& runs = j["dynamics"]["large_signal"]["runs"];
    double n = 0;
    for (const auto& run : runs)
      if (run.contains("ratings") && run["ratings"].is_array() && !run["ratings"].empty()) ++n;
    if (!runs.empty()) {
      energy_ls = dynamics::largest_relief_energy(recorded_relief_energies(runs, false)).value_or(0.0);
      beyond = n;
    }
  }
  std::optional<double> errors, warnings;
  if (j.is_object() && j.contains("findings") && j["findings"].is_array()) {
    errors = warnings = 0.0;
    for (const auto& f : j["findings"]) {
      const std::string level =
          f.contains("severity") && f["severity"].is_string() ? f["severity"].get<std::string>() : "";
      if (level == "error") *errors += 1;
      if (level == "warning") *warnings += 1;
    }
  }
  num(worst, 1, 1);
  rows.csv.push_back(energy ? fmt::format("{}", *energy) : "");
  rows.pdf.push_back(energy ? fmt::format("{:.4g}", *energy) : "");
  rows.csv.push_back(excluded);
  rows.csv.push_back(energy_ls ? fmt::format("{}", *energy_ls) : "");
  rows.csv.push_back(beyond ? fmt::format("{}", *beyond) : "");
  rows.csv.push_back(errors ? fmt::format("{}", *errors) : "");
  rows.csv.push_back(warnings ? fmt::format("{}", *warnings) : "");
  rows.pdf.push_back(errors ? fmt::format("{:.0f} / {:.0f}", *errors, *warnings) : "");
  const bool failed = e.status == "failed";
  rows.csv.push_back(failed ? "" : e.name + "/dossier.pdf");
  rows.csv.push_back(fmt::format("{}", e.code));
  rows.csv.push_back(e.message);
  // The PDF's last column: the dossier, or the first problem of a failure (the CSV has them all).
  rows.pdf.push_back(failed ? e.message.substr(0, std::min<std::size_t>(e.message.find('\n'), 160))
                            : e.name + "/dossier.pdf");
  return rows;
}

/// The columns of index.csv, in order (documented in docs/results.md). The text columns are
/// escaped by csv_text; the numbers are SI.
constexpr const char* index_csv_header =
    "case,status,circuit,actuator_id,pump_id,pump_pressure_pa,relief_setting_pa,shaft_power_w,"
    "damping_ratio_uncompensated,damping_ratio_compensated,worst_overshoot_pct,max_relief_energy_j,"
    "relief_energy_excluded_runs,max_relief_energy_large_signal_j,runs_beyond_ratings,errors,warnings,"
    "dossier,"
    "exit_code,message\n";

/// Which index.csv columns hold numbers (written as they are) rather than text (escaped).
bool index_csv_numeric(std::size_t column) {
  return (column >= 5 && column <= 11) || (column >= 13 && column <= 16) || column == 18;
}

const std::vector<report::column>& index_columns() {
  using report::align;
  static const std::vector<report::column> c = {{"case", "", align::left, 1.6},
                                                {"status", "", align::left, 0.9},
                                                {"circuit", "", align::left, 0.7},
                                                {"actuator", "", align::left, 1.4},
                                                {"pump", "", align::left, 1.4},
                                                {"pump pressure", "bar", align::decimal, 0.9},
                                                {"relief setting", "bar", align::decimal, 0.9},
                                                {"shaft power", "kW", align::decimal, 0.8},
                                                {"ζ uncomp.", "", align::decimal, 0.7},
                                                {"ζ comp.", "", align::decimal, 0.7},
                                                {"worst overshoot", "%", align::decimal, 0.8},
                                                {"max relief energy", "J", align::decimal, 0.9},
                                                {"errors / warnings", "", align::left, 0.8},
                                                {"dossier / message", "", align::left, 2.4}};
  return c;
}

/// One case of a batch: its dossier written, or left as it is when its inputs did not change,
/// or the reason it failed.
batch_entry run_one(const batch_options& o, const std::string& case_path) {
  batch_entry e;
  e.case_path = case_path;
  e.name = fs::path(case_path).stem().string();
  try {
    dossier_options d = o.dossier;
    d.case_path = case_path;
    d.case_threads = 1;  // the cases are the parallel work
    const std::string hash = inputs_hash(case_path, d);
    const fs::path dir = fs::path(d.out) / e.name;
    std::error_code ec;
    if (!o.force && fs::exists(dir / "dossier.pdf", ec) && slurp((dir / hash_file).string()) == hash + "\n") {
      e.status = "unchanged";
    } else {
      std::vector<output_file> files = compute_dossier(d).files;
      files.push_back({hash_file, hash + "\n"});
      e.message = replace_directory(d.out, e.name, files);  // a warning, or ""
      e.status = "written";
    }
  } catch (const input_error& x) {
    e = {e.case_path, e.name, "failed", x.what(), static_cast<int>(exit_code::bad_input)};
  } catch (const infeasible_error& x) {
    e = {e.case_path, e.name, "failed", std::string("no feasible design: ") + x.what(),
         static_cast<int>(exit_code::infeasible)};
  } catch (const output_error& x) {
    e = {e.case_path, e.name, "failed", x.what(), static_cast<int>(exit_code::output)};
  } catch (const std::bad_alloc&) {
    e = {e.case_path, e.name, "failed",
         "out of memory: the case needs more memory than the process may have; a larger [dynamics] step or "
         "shorter scenario durations need less",
         static_cast<int>(exit_code::output)};
  } catch (const std::exception& x) {
    e = {e.case_path, e.name, "failed", std::string("internal error: ") + x.what(),
         static_cast<int>(exit_code::internal)};
  }
  return e;
}

/// The archive index of a batch: index.csv and index.pdf (landscape) in the output root, one row
/// a case, failed rows emphasised.
}  // namespace

void write_batch_index(const std::string& out, const std::vector<batch_entry>& entries) {
  report::data_table table;
  table.columns = index_columns();
  std::string csv = index_csv_header;
  for (const auto& e : entries) {
    const auto rows = index_row(e, out);
    for (std::size_t i = 0; i < rows.csv.size(); ++i) {
      if (i) csv += ',';
      csv += index_csv_numeric(i) ? rows.csv[i] : csv_text(rows.csv[i]);
    }
    csv += "\n";
    table.rows.push_back(rows.pdf);
    table.emphasised.push_back(e.status == "failed");
  }
  report::document doc;
  doc.meta = {"hstcad archive index",
              "hstcad",
              fmt::format("{} cases", entries.size()),
              "hstcad, index",
              "index",
              "-",
              ""};
  doc.sections.push_back({"index",
                          "Archive index",
                          {report::heading{1, "Archive index"},
                           report::paragraph{fmt::format("{} cases; failed rows in bold. Each dossier is at "
                                                         "<case>/dossier.pdf beside this index.",
                                                         entries.size()),
                                             false, false},
                           table}});
  report::page_geometry g;
  std::swap(g.width_mm, g.height_mm);  // landscape: the index is wide
  report::styles st;
  const render::pango_measurer m(st);
  const auto lo = report::lay_out(doc, g, st, m);
  write_atomically(out, "", {{"index.csv", csv}, {"index.pdf", render::pdf(lo, doc.meta, st, version())}});
}

shard_spec parse_shard(const std::string& text) {
  const auto refuse = [&](const std::string& rule) {
    throw_input({"command line", 0, 0}, "--shard", fmt::format("\"{}\"", printable(text)), rule);
  };
  const auto slash = text.find('/');
  const auto digits = [](std::string_view v) {
    return !v.empty() && v.size() <= 6 &&
           std::all_of(v.begin(), v.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
  };
  if (slash == std::string::npos || !digits(std::string_view(text).substr(0, slash)) ||
      !digits(std::string_view(text).substr(slash + 1)))
    refuse("expected K/N, two decimal numbers such as 0/4 (shard K of N, K counting from 0)");
  const unsigned long k = std::stoul(text.substr(0, slash)), n = std::stoul(text.substr(slash + 1));
  if (n < 1 || n > max_shards) refuse(fmt::format("N must be in [1, {}]", max_shards));
  if (k >= n)
    refuse(
        fmt::format("K must be less than N: K counts from 0, as SLURM_ARRAY_TASK_ID does with "
                    "--array=0-{}, so the shards are 0/{} to {}/{}",
                    n - 1, n, n - 1, n));
  return {static_cast<unsigned>(k), static_cast<unsigned>(n)};
}

namespace {

/// The hash of a batch's case list, in input order: every shard of one run has the same.
std::string case_list_sha256(const std::vector<std::string>& cases) {
  std::string all;
  for (const auto& c : cases) all += c + '\n';
  return sha256_hex(all);
}

}  // namespace

std::uint64_t record_count(const nlohmann::json& j, const std::string& field, std::uint64_t lo,
                           std::uint64_t hi, const std::string& path) {
  const auto dot = field.rfind('.');
  const std::string key = dot == std::string::npos ? field : field.substr(dot + 1);
  if (!j.is_object() || !j.contains(key))
    throw_input({path, 0, 0}, field, "", "missing: the record needs it");
  const auto& v = j[key];
  const std::string shown = printable(v.dump());
  if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0))
    throw_input({path, 0, 0}, field, shown.substr(0, 60), "must be a whole number (a JSON integer)");
  const auto n = v.get<std::uint64_t>();
  if (n < lo || n > hi) throw_input({path, 0, 0}, field, shown, fmt::format("must lie in [{}, {}]", lo, hi));
  return n;
}

std::string record_text(const nlohmann::json& j, const std::string& field, const std::string& path) {
  const auto dot = field.rfind('.');
  const std::string key = dot == std::string::npos ? field : field.substr(dot + 1);
  if (!j.is_object() || !j.contains(key) || !j[key].is_string())
    throw_input({path, 0, 0}, field, "", "missing or not a string: the record needs it");
  return j[key].get<std::string>();
}

shard_spec record_shard(const nlohmann::json& j, const std::string& path) {
  if (const std::string tool = record_text(j, "tool", path); tool != tool_and_version())
    throw_input({path, 0, 0}, "tool", printable(tool),
                fmt::format("the record is of another hstcad than this one (hstcad {}): run the shards again",
                            version()));
  const auto n = static_cast<unsigned>(record_count(j, "shards", 1, max_shards, path));
  return {static_cast<unsigned>(record_count(j, "shard", 0, n - 1, path)), n};
}

std::string record_sha256(const nlohmann::json& j, const std::string& field, const std::string& path) {
  std::string h = record_text(j, field, path);
  if (!is_sha256_hex(h))
    throw_input({path, 0, 0}, field, printable(h).substr(0, 80), "must be 64 lowercase hexadecimal digits");
  return h;
}

batch_record read_batch_record(const std::string& path, const std::string& text) {
  batch_record r;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& x) {
    throw_input({path, 0, 0}, "", "", fmt::format("not a batch shard's record: {}", x.what()));
  }
  r.shard = record_shard(j, path);
  r.cases = static_cast<std::size_t>(record_count(j, "cases", 1, max_record_cases, path));
  r.cases_sha256 = record_sha256(j, "cases_sha256", path);
  if (!j.contains("entries") || !j["entries"].is_array())
    throw_input({path, 0, 0}, "entries", "", "missing or not an array: the record needs it");
  const auto& es = j["entries"];
  if (es.size() > r.cases)
    throw_input({path, 0, 0}, "entries", fmt::format("{} entries", es.size()),
                fmt::format("a record has at most its batch's {} cases", r.cases));
  for (std::size_t i = 0; i < es.size(); ++i) {
    const auto& e = es[i];
    const std::string at = fmt::format("entries[{}]", i);
    const auto position = static_cast<std::size_t>(record_count(e, at + ".position", 0, r.cases - 1, path));
    batch_entry b{
        record_text(e, at + ".case_path", path), record_text(e, at + ".name", path),
        record_text(e, at + ".status", path), record_text(e, at + ".message", path),
        static_cast<int>(record_count(e, at + ".code", 0, static_cast<int>(exit_code::internal), path))};
    // The name is the index's link to the case's folder (index.csv, index.pdf): a plain name, the
    // case file's own.
    if (const std::string why = why_not_plain_name(b.name); !why.empty())
      throw_input({path, 0, 0}, at + ".name", printable(b.name), why);
    if (std::filesystem::path(b.case_path).stem().string() != b.name)
      throw_input({path, 0, 0}, at + ".name", printable(b.name),
                  fmt::format("must be the stem of its case_path \"{}\"", printable(b.case_path)));
    if (b.status != "written" && b.status != "unchanged" && b.status != "failed")
      throw_input({path, 0, 0}, at + ".status", printable(b.status), "must be written, unchanged or failed");
    if ((b.status == "failed") != (b.code != 0))
      throw_input({path, 0, 0}, at + ".code", std::to_string(b.code),
                  "a failed case has the exit code of its failure (1 to 4), a written or unchanged one 0");
    r.entries.emplace_back(position, std::move(b));
  }
  return r;
}

std::vector<batch_entry> run_batch(const batch_options& o, std::ostream& progress, bool terminal) {
  const auto all = collect_cases(o.inputs);
  // A shard's cases: those whose name is at position K, K + N, … of the sorted names (the names
  // are distinct: collect_cases refused two of one name), kept in input order.
  std::vector<std::size_t> positions;
  if (o.shard) {
    std::vector<std::string> names;
    names.reserve(all.size());
    for (const auto& c : all) names.push_back(fs::path(c).stem().string());
    std::vector<std::string> sorted = names;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 0; k < all.size(); ++k) {
      const auto at = std::lower_bound(sorted.begin(), sorted.end(), names[k]) - sorted.begin();
      if (in_shard(static_cast<std::size_t>(at), *o.shard)) positions.push_back(k);
    }
  } else {
    for (std::size_t k = 0; k < all.size(); ++k) positions.push_back(k);
  }
  std::vector<std::string> cases;
  cases.reserve(positions.size());
  for (const std::size_t k : positions) cases.push_back(all[k]);
  std::vector<batch_entry> entries(cases.size());
  std::atomic<std::size_t> done{0};
  std::mutex out_mutex;
  const auto report_progress = [&](const batch_entry& e) {
    const std::lock_guard<std::mutex> lock(out_mutex);
    const std::size_t n = ++done;
    if (terminal) {
      const int width = 30, filled = static_cast<int>(width * n / cases.size());
      progress << fmt::format("\r[{}{}] {}/{} {:<30}", std::string(filled, '#'),
                              std::string(width - filled, '.'), n, cases.size(),
                              printable(e.name.substr(0, 30)))
               << std::flush;
      if (!e.message.empty()) progress << "\n" << printable(e.case_path + ": " + e.message) << "\n";
    } else {
      progress << printable(fmt::format("[{}/{}] {}: {}{}\n", n, cases.size(), e.name, e.status,
                                        e.message.empty() ? "" : " — " + e.message));
    }
  };
  run_parallel(cases.size(), o.jobs, [&](std::size_t k) {
    entries[k] = run_one(o, cases[k]);
    report_progress(entries[k]);
  });
  if (terminal && !cases.empty()) progress << "\n";

  if (!o.shard) {
    write_batch_index(o.dossier.out, entries);
    return entries;
  }
  // The shard's record: what the index needs and cannot read from the case folders (the status
  // of each case in this run, and a failure's message and exit code).
  nlohmann::ordered_json j;
  j["kind"] = "batch";
  j["tool"] = tool_and_version();
  j["shard"] = o.shard->k;
  j["shards"] = o.shard->n;
  j["cases"] = all.size();
  j["cases_sha256"] = case_list_sha256(all);
  auto& es = j["entries"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < entries.size(); ++i)
    es.push_back({{"position", positions[i]},
                  {"name", entries[i].name},
                  {"case_path", entries[i].case_path},
                  {"status", entries[i].status},
                  {"code", entries[i].code},
                  {"message", entries[i].message}});
  write_shard_record(o.dossier.out, fmt::format("batch.{}-of-{}.json", o.shard->k, o.shard->n), json_text(j));
  return entries;
}

}  // namespace hstcad::app
