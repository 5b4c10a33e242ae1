#include "app/explore.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>
#include <tuple>

#include "app/batch.hpp"
#include "app/output.hpp"
#include "core/parallel.hpp"
#include "core/sha256.hpp"
#include "core/strings.hpp"
#include "core/version.hpp"
#include "dynamics/frequency.hpp"

namespace hstcad::app {

namespace {

std::string num(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? fmt::format("{}", *v) : "";
}

nlohmann::ordered_json json_num(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::string alternatives_csv(const explore::exploration& x) {
  std::string csv =
      "rank,alternative,motor_type,drive,reductor_ratio,pump_type,pump_construction,system_pressure_pa,motor_"
      "id,"
      "pump_id,feasible,on_front,dominated_by,pump_displacement_m3_per_rad,motor_displacement_m3_per_rad";
  for (const auto& c : explore::explore_criteria()) csv += "," + c.column;
  csv += ",k_p_rad_per_pa,tightest_rule,relief_energy_excluded_runs,reason\n";
  std::size_t rank = 0;
  for (const std::size_t i : x.order) {
    const auto& a = x.alts[i];
    std::vector<std::string> row{a.feasible ? std::to_string(++rank) : "",
                                 csv_text(a.id),
                                 csv_text(a.motor_type),
                                 a.motor_type.empty() ? "" : (a.direct ? "direct" : "reductor"),
                                 a.motor_type.empty() ? "" : fmt::format("{}", a.N),
                                 csv_text(a.pump_type),
                                 csv_text(a.pump_construction),
                                 fmt::format("{}", a.p_s),
                                 csv_text(a.motor_id),
                                 csv_text(a.pump_id),
                                 a.feasible ? "1" : "0",
                                 a.on_front() ? "1" : "0",
                                 a.dominated_by ? std::to_string(*a.dominated_by) : "",
                                 a.feasible ? fmt::format("{}", a.D_p) : "",
                                 a.feasible && a.D_m > 0 ? fmt::format("{}", a.D_m) : ""};
    for (const auto& v : a.values) row.push_back(num(v));
    row.push_back(num(a.K_p));
    row.push_back(csv_text(a.tightest_rule));
    row.push_back(csv_text(a.relief_energy_excluded_runs));
    row.push_back(csv_text(a.reason));
    for (std::size_t k = 0; k < row.size(); ++k) csv += (k ? "," : "") + row[k];
    csv += "\n";
  }
  return csv;
}

namespace {

std::string explore_json(const explore::exploration& x) {
  nlohmann::ordered_json j;
  j["tool"] = tool_and_version();
  j["case"] = x.input->name;
  j["case_file"] = x.input->path;
  j["case_sha256"] = x.case_sha256;
  std::size_t feasible = 0, front = 0;
  for (const auto& a : x.alts) {
    feasible += a.feasible;
    front += a.on_front();
  }
  j["alternatives_count"] = x.alts.size();
  j["feasible_count"] = feasible;
  j["front_count"] = front;
  j["ranked_over"] = x.criteria;
  j["order"] =
      "by the number of feasible alternatives dominating it (0: on the Pareto front), then by the first "
      "criterion "
      "ranked over (better first), then by alternative index; infeasible alternatives last, by index; a "
      "missing "
      "value counts as the worst";
  auto& cs = j["criteria"] = nlohmann::ordered_json::array();
  for (const auto& c : explore::explore_criteria())
    cs.push_back({{"key", c.key},
                  {"column", c.column},
                  {"label", c.label},
                  {"unit", c.si_unit},
                  {"better", c.sense == explore::better::smaller ? "smaller" : "larger"}});
  auto& as = j["alternatives"] = nlohmann::ordered_json::array();
  std::size_t rank = 0;
  for (const std::size_t i : x.order) {
    const auto& a = x.alts[i];
    nlohmann::ordered_json e;
    e["id"] = a.id;
    e["rank"] = a.feasible ? nlohmann::ordered_json(++rank) : nlohmann::ordered_json(nullptr);
    e["description"] = a.description();
    e["motor_type"] = a.motor_type;
    e["drive"] = {{"direct", a.direct}, {"ratio", a.N}};
    e["pump_type"] = a.pump_type;
    e["pump_construction"] = a.pump_construction;
    e["system_pressure_pa"] = a.p_s;
    e["feasible"] = a.feasible;
    e["reason"] = a.reason;
    e["motor_id"] = a.motor_id;
    e["pump_id"] = a.pump_id;
    e["on_front"] = a.on_front();
    e["dominated_by"] =
        a.dominated_by ? nlohmann::ordered_json(*a.dominated_by) : nlohmann::ordered_json(nullptr);
    e["pump_displacement_m3_per_rad"] = json_num(a.feasible ? std::optional(a.D_p) : std::nullopt);
    e["motor_displacement_m3_per_rad"] = json_num(a.D_m > 0 ? std::optional(a.D_m) : std::nullopt);
    e["k_p_rad_per_pa"] = json_num(a.K_p);
    e["tightest_rule"] = a.tightest_rule;
    e["relief_energy_excluded_runs"] = a.relief_energy_excluded_runs;
    auto& v = e["criteria"] = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < a.values.size(); ++k)
      v[explore::explore_criteria()[k].column] = json_num(a.values[k]);
    as.push_back(std::move(e));
  }
  return json_text(j);
}

}  // namespace

namespace {

/// What every exploration reads before it evaluates: the case, the catalogues, the alternatives.
struct exploration_inputs {
  case_file c;
  catalogue::library lib;
  std::vector<case_file> cases;
};

exploration_inputs read_exploration(const dossier_options& d) {
  check_out_root(d.out);
  check_utf8_path("case file", d.case_path);
  check_utf8_path("--catalogues", d.catalogues);
  check_case_name(d.case_path);
  exploration_inputs in;
  in.c = read_case(d.case_path);
  const case_file& c = in.c;
  if (!c.explore.present)
    throw_input({d.case_path, 0, 0}, "explore", "",
                "the case has no [explore] table: nothing to vary (docs/case-format.md, section [explore])");
  // The folder's name is checked before any work, as the case's is.
  if (const std::string why = why_not_plain_name(c.name + "-explore"); !why.empty())
    throw_input({d.case_path, 0, 0}, "", "",
                fmt::format("the exploration's folder \"{}-explore\" under --out is not a plain name: {}",
                            printable(c.name), why));
  in.lib = catalogue::load_library(d.catalogues);
  in.cases = explore::alternative_cases(c);
  return in;
}

/// Evaluates the alternatives at `indices` into their slots of `alts`, on `jobs` threads.
void evaluate_all(const exploration_inputs& in, const std::vector<std::size_t>& indices, unsigned jobs,
                  std::vector<explore::alternative>& alts) {
  // Each alternative is designed and simulated on its own into its slot: the outputs do not
  // depend on the number of workers or their scheduling.
  run_parallel(indices.size(), jobs, [&](std::size_t k) {
    const std::size_t i = indices[k];
    alts[i] = explore::evaluate(in.cases[i], in.lib, i, in.cases.size());
  });
}

/// The ranking and every output file of an exploration whose alternatives are evaluated.
explore_files finish_exploration(const explore_options& o, const exploration_inputs& in,
                                 std::vector<explore::alternative> alts, exploration_writer& w) {
  const dossier_options& d = o.dossier;
  const case_file& c = in.c;
  const catalogue::library& lib = in.lib;
  const std::vector<case_file>& cases = in.cases;
  explore_files out;
  out.folder = c.name + "-explore";
  auto& x = out.x;
  x.input = &c;
  x.alts = std::move(alts);

  // Without a dynamic model (a cylinder, an open circuit, no [dynamics]) the default's dynamic
  // criteria would have no value anywhere: the default is then the design-point pair.
  const bool dynamic =
      c.dynamics.present && c.actuator == actuator_kind::motor && c.circuit == circuit_kind::closed;
  x.criteria = !c.explore.criteria.empty() ? c.explore.criteria
               : dynamic                   ? default_explore_criteria()
                         : std::vector<std::string>{"shaft_power", "installed_displacement"};
  x.order = explore::rank_alternatives(x.alts, x.criteria);
  x.tool_version = version();
  x.case_sha256 = sha256_hex(c.text);
  const report::dossier_template tpl = template_for(c, d);
  x.date = dossier_date(c, tpl, d.date_today);

  // The top alternatives computed again in full (design run, dynamics), for the side-by-side
  // table and the --dossiers: the criteria pass keeps no trajectories. Each dossier is written
  // into the staging folder as soon as it is rendered, and the alternative's samples are freed
  // then: the exploration holds one dossier at a time, and of the first three only what their
  // key figures need (issue 25).
  std::vector<std::shared_ptr<dossier_case>> top;
  const std::size_t wanted = std::max<std::size_t>(3, o.dossiers);
  std::size_t computed = 0;
  for (const std::size_t i : x.order) {
    if (computed >= wanted || !x.alts[i].feasible) break;
    const std::size_t rank = computed++;
    auto k = std::make_shared<dossier_case>(complete_case(design_case(cases[i], lib), d));
    if (rank < o.dossiers) {
      const std::string& id = x.alts[i].id;
      std::vector<output_file> files = dossier_of(k, o.jobs).files;
      for (auto& f : files) f.name = fmt::format("{}/{}", id, f.name);
      // The alternative's own case file: `hstcad dossier` of it gives the files above.
      files.push_back({fmt::format("{}/{}.toml", id, k->r.input.name), k->r.input.text});
      w.add(out.folder, files);
    }
    if (rank < 3) {
      if (k->dyn) dynamics::drop_samples(*k->dyn);
      top.push_back(std::move(k));
    }
  }
  std::vector<report::dossier_input> inputs;
  inputs.reserve(top.size());
  for (const auto& k : top) inputs.push_back(input_of(*k));
  const report::document doc = report::assemble_exploration(x, inputs, tpl);

  std::vector<output_file> files;
  files.push_back({"alternatives.csv", alternatives_csv(x)});
  files.push_back({"explore.json", explore_json(x)});
  out.pages = render_document(doc, tpl, o.jobs, files);
  w.add(out.folder, files);
  // x.input points at the caller's case, which may end before the result: the caller gets the
  // case through the alternatives.
  x.input = nullptr;
  return out;
}

std::string real(double v) {
  return fmt::format("{}", v);
}

/// Reads back real(v): the shortest form that is the same double, also inf and nan.
double real_of(const nlohmann::json& j) {
  const std::string s = j.get<std::string>();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') throw std::runtime_error("not a number: \"" + s + "\"");
  return v;
}

nlohmann::ordered_json optional_real(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(real(*v)) : nlohmann::ordered_json(nullptr);
}

std::optional<double> optional_real_of(const nlohmann::json& j) {
  return j.is_null() ? std::nullopt : std::optional(real_of(j));
}

/// An evaluated alternative as a shard records it: every field, each double exactly.
nlohmann::ordered_json alternative_record(const explore::alternative& a) {
  nlohmann::ordered_json e;
  e["index"] = a.index;
  e["id"] = a.id;
  e["motor_type"] = a.motor_type;
  e["pump_type"] = a.pump_type;
  e["pump_construction"] = a.pump_construction;
  e["N"] = real(a.N);
  e["direct"] = a.direct;
  e["p_s"] = real(a.p_s);
  e["feasible"] = a.feasible;
  e["reason"] = a.reason;
  e["motor_id"] = a.motor_id;
  e["pump_id"] = a.pump_id;
  e["D_p"] = real(a.D_p);
  e["D_m"] = real(a.D_m);
  e["tightest_rule"] = a.tightest_rule;
  e["relief_energy_excluded_runs"] = a.relief_energy_excluded_runs;
  e["K_p"] = optional_real(a.K_p);
  auto& v = e["values"] = nlohmann::ordered_json::array();
  for (const auto& x : a.values) v.push_back(optional_real(x));
  return e;
}

explore::alternative alternative_of(const nlohmann::json& e) {
  explore::alternative a;
  a.index = e.at("index").get<std::size_t>();
  a.id = e.at("id").get<std::string>();
  a.motor_type = e.at("motor_type").get<std::string>();
  a.pump_type = e.at("pump_type").get<std::string>();
  a.pump_construction = e.at("pump_construction").get<std::string>();
  a.N = real_of(e.at("N"));
  a.direct = e.at("direct").get<bool>();
  a.p_s = real_of(e.at("p_s"));
  a.feasible = e.at("feasible").get<bool>();
  a.reason = e.at("reason").get<std::string>();
  a.motor_id = e.at("motor_id").get<std::string>();
  a.pump_id = e.at("pump_id").get<std::string>();
  a.D_p = real_of(e.at("D_p"));
  a.D_m = real_of(e.at("D_m"));
  a.tightest_rule = e.at("tightest_rule").get<std::string>();
  a.relief_energy_excluded_runs = e.at("relief_energy_excluded_runs").get<std::string>();
  a.K_p = optional_real_of(e.at("K_p"));
  for (const auto& x : e.at("values")) a.values.push_back(optional_real_of(x));
  if (a.values.size() != explore::explore_criteria().size())
    throw std::runtime_error(fmt::format("{} criteria where this hstcad has {}", a.values.size(),
                                         explore::explore_criteria().size()));
  return a;
}

/// The options a shard ran with, which the index step runs the rest with. Paths as given.
/// The SHA-256 over what the catalogues and the template an exploration reads hash to: a line a
/// file, "<file name> <its SHA-256>", catalogues first.
std::string inputs_sha256(const exploration_inputs& in, const dossier_options& d) {
  std::string lines;
  for (std::size_t i = 0; i < in.lib.files.size() && i < in.lib.file_sha256.size(); ++i)
    lines += std::filesystem::path(in.lib.files[i]).filename().string() + " " + in.lib.file_sha256[i] + "\n";
  const report::dossier_template tpl = template_for(in.c, d);
  for (std::size_t i = 0; i < tpl.files.size() && i < tpl.file_sha256.size(); ++i)
    lines += std::filesystem::path(tpl.files[i]).filename().string() + " " + tpl.file_sha256[i] + "\n";
  return sha256_hex(lines);
}

nlohmann::ordered_json options_record(const explore_options& o, const std::string& inputs_hash) {
  const dossier_options& d = o.dossier;
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  std::error_code ec;
  return {{"case_path", d.case_path},
          {"working_directory", std::filesystem::current_path(ec).string()},
          {"catalogues", d.catalogues},
          {"templates_dir", d.templates_dir},
          {"template_path", d.template_path},
          {"png_dpi", d.png_dpi ? nlohmann::ordered_json(real(*d.png_dpi)) : nlohmann::ordered_json(nullptr)},
          {"date_today", d.date_today},
          {"dossiers", o.dossiers},
          {"source_date_epoch", epoch ? nlohmann::ordered_json(epoch) : nlohmann::ordered_json(nullptr)},
          {"inputs_sha256", inputs_hash}};
}

}  // namespace

void exploration_writer::add(const std::string& folder, const std::vector<output_file>& files) {
  if (!stage_) {
    folder_ = folder;
    stage_.emplace(out_, folder);
  } else if (folder != folder_) {
    throw std::logic_error("an exploration writes one folder");
  }
  stage_->add(files);
}

std::string exploration_writer::publish() {
  if (!stage_) throw std::logic_error("an exploration with no files");
  return stage_->publish();
}

explore_files compute_exploration(const explore_options& o, exploration_writer& w) {
  const exploration_inputs in = read_exploration(o.dossier);
  std::vector<explore::alternative> alts(in.cases.size());
  std::vector<std::size_t> all(in.cases.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  evaluate_all(in, all, o.jobs, alts);
  return finish_exploration(o, in, std::move(alts), w);
}

explore_shard_result run_explore_shard(const explore_options& o, const shard_spec& s) {
  const exploration_inputs in = read_exploration(o.dossier);
  // The alternatives are numbered in enumeration order, which is their sorted order: shard K
  // takes a(K+1), a(K+1+N), …
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < in.cases.size(); ++i)
    if (in_shard(i, s)) mine.push_back(i);
  std::vector<explore::alternative> alts(in.cases.size());
  evaluate_all(in, mine, o.jobs, alts);

  explore_shard_result r;
  r.folder = in.c.name + "-explore";
  r.count = in.cases.size();
  nlohmann::ordered_json j;
  j["kind"] = "explore";
  j["tool"] = tool_and_version();
  j["folder"] = r.folder;
  j["shard"] = s.k;
  j["shards"] = s.n;
  j["alternatives_count"] = in.cases.size();
  j["case_sha256"] = sha256_hex(in.c.text);
  j["options"] = options_record(o, inputs_sha256(in, o.dossier));
  auto& as = j["alternatives"] = nlohmann::ordered_json::array();
  for (const std::size_t i : mine) {
    as.push_back(alternative_record(alts[i]));
    ++r.evaluated;
    r.feasible += alts[i].feasible;
  }
  r.record = fmt::format("{}.{}-of-{}.json", r.folder, s.k, s.n);
  write_shard_record(o.dossier.out, r.record, json_text(j));
  return r;
}

explore_record read_explore_record(const std::string& path, const std::string& text) {
  explore_record r;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& x) {
    throw_input({path, 0, 0}, "", "", fmt::format("not an exploration shard's record: {}", x.what()));
  }
  // Every field against its range (issue 25: records are untrusted input; docs/cluster.md).
  r.shard = record_shard(j, path);
  r.folder = record_text(j, "folder", path);
  r.count = static_cast<std::size_t>(record_count(j, "alternatives_count", 1, max_alternatives, path));
  r.case_sha256 = record_sha256(j, "case_sha256", path);
  if (!j.contains("options") || !j["options"].is_object())
    throw_input({path, 0, 0}, "options", "", "missing or not an object: the record needs it");
  const auto& op = j["options"];
  r.options = op.dump();
  r.o.dossier.case_path = record_text(op, "options.case_path", path);
  // The folder is the one the case implies: a record cannot aim index at another case's folder.
  const std::string implied = std::filesystem::path(r.o.dossier.case_path).stem().string() + "-explore";
  if (r.folder != implied)
    throw_input({path, 0, 0}, "folder", printable(r.folder),
                fmt::format("must be the case's own exploration folder, \"{}\"", printable(implied)));
  if (const std::string why = why_not_plain_name(r.folder); !why.empty())
    throw_input({path, 0, 0}, "folder", printable(r.folder), why);
  r.working_directory = record_text(op, "options.working_directory", path);
  r.o.dossier.catalogues = record_text(op, "options.catalogues", path);
  r.o.dossier.templates_dir = record_text(op, "options.templates_dir", path);
  r.o.dossier.template_path = record_text(op, "options.template_path", path);
  // png_dpi as the shard wrote it (real(): the number's shortest exact text), or null.
  if (!op.contains("png_dpi") || !(op["png_dpi"].is_null() || op["png_dpi"].is_string()))
    throw_input({path, 0, 0}, "options.png_dpi", "", "must be null or a number written as text (\"150\")");
  if (!op["png_dpi"].is_null()) {
    double dpi = NAN;
    try {
      dpi = real_of(op["png_dpi"]);
    } catch (const std::exception&) {
    }
    if (!std::isfinite(dpi) || dpi < 30 || dpi > 600)
      throw_input({path, 0, 0}, "options.png_dpi", printable(op["png_dpi"].dump()),
                  "must lie in [30, 600], as --png-dpi");
    r.o.dossier.png_dpi = dpi;
  }
  if (!op.contains("date_today") || !op["date_today"].is_boolean())
    throw_input({path, 0, 0}, "options.date_today", "", "missing or not a boolean: the record needs it");
  r.o.dossier.date_today = op["date_today"].get<bool>();
  r.o.dossiers = static_cast<unsigned>(record_count(op, "options.dossiers", 0, max_explore_dossiers, path));
  if (!op.contains("source_date_epoch") ||
      !(op["source_date_epoch"].is_null() || op["source_date_epoch"].is_string()))
    throw_input({path, 0, 0}, "options.source_date_epoch", "", "must be null or a string");
  if (!op["source_date_epoch"].is_null()) r.source_date_epoch = op["source_date_epoch"].get<std::string>();
  r.inputs_sha256 = record_sha256(op, "options.inputs_sha256", path);
  if (!j.contains("alternatives") || !j["alternatives"].is_array())
    throw_input({path, 0, 0}, "alternatives", "", "missing or not an array: the record needs it");
  if (j["alternatives"].size() > r.count)
    throw_input({path, 0, 0}, "alternatives", fmt::format("{} entries", j["alternatives"].size()),
                fmt::format("a record has at most its exploration's {} alternatives", r.count));
  std::size_t i = 0;
  for (const auto& e : j["alternatives"]) {
    try {
      r.alts.push_back(alternative_of(e));
    } catch (const std::exception& x) {
      throw_input({path, 0, 0}, fmt::format("alternatives[{}]", i), "",
                  fmt::format("not an alternative: {}", x.what()));
    }
    ++i;
  }
  return r;
}

explore_files assemble_explore_shards(const std::vector<explore_record>& records, const std::string& out,
                                      unsigned jobs, exploration_writer& w) {
  const explore_record& first = records.front();
  explore_options o = first.o;
  o.dossier.out = out;
  o.jobs = jobs;
  const std::string where = (std::filesystem::path(out) / shard_records_dir / (first.folder + ".*")).string();
  // The paths are used as the shards were given them (explore.json and results.json hold them):
  // relative ones only mean the same from the same working directory.
  std::error_code ec;
  const std::string here = std::filesystem::current_path(ec).string();
  for (const std::string* p :
       {&o.dossier.case_path, &o.dossier.catalogues, &o.dossier.templates_dir, &o.dossier.template_path})
    if (!p->empty() && std::filesystem::path(*p).is_relative() && here != first.working_directory)
      throw_input(
          {where, 0, 0}, "", "",
          fmt::format("the shards ran in {} with the relative path \"{}\": run hstcad index from that "
                      "folder (here: {})",
                      first.working_directory, *p, here));
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  if (first.source_date_epoch != (epoch ? std::optional<std::string>(epoch) : std::nullopt))
    throw_input({where, 0, 0}, "SOURCE_DATE_EPOCH", epoch ? epoch : "(unset)",
                fmt::format("the shards ran with SOURCE_DATE_EPOCH {}: the index step needs the same, since "
                            "the dossier is dated by it",
                            first.source_date_epoch.value_or("unset")));
  const exploration_inputs in = read_exploration(o.dossier);
  if (sha256_hex(in.c.text) != first.case_sha256 || in.cases.size() != first.count)
    throw_input({o.dossier.case_path, 0, 0}, "", "",
                fmt::format("the case changed after the shards ran ({}): run the shards again", where));
  if (inputs_sha256(in, o.dossier) != first.inputs_sha256)
    throw_input(
        {where, 0, 0}, "options.inputs_sha256", first.inputs_sha256,
        fmt::format("the catalogues ({}) and templates the records name are not what the shards read: "
                    "they changed since, or the record is not a shard's; run the shards again",
                    printable(o.dossier.catalogues)));
  std::vector<explore::alternative> alts(in.cases.size());
  std::vector<bool> seen(in.cases.size(), false);
  for (const auto& r : records)
    for (const auto& a : r.alts) {
      if (a.index >= alts.size() || seen[a.index] || !in_shard(a.index, r.shard))
        throw_input(
            {where, 0, 0}, "", "",
            fmt::format("alternative {} is out of place in shard {}/{}", a.index, r.shard.k, r.shard.n));
      seen[a.index] = true;
      alts[a.index] = a;
    }
  for (std::size_t i = 0; i < seen.size(); ++i)
    if (!seen[i])
      throw_input({where, 0, 0}, "", "",
                  fmt::format("no shard has alternative {} of {}", i + 1, seen.size()));
  return finish_exploration(o, in, std::move(alts), w);
}

void run_explore(const explore_options& o, std::ostream& out) {
  exploration_writer w(o.dossier.out);
  const explore_files f = compute_exploration(o, w);
  if (const std::string warning = w.publish(); !warning.empty())
    out << "hstcad: warning: " << warning << '\n';
  std::size_t feasible = 0, front = 0;
  for (const auto& a : f.x.alts) {
    feasible += a.feasible;
    front += a.on_front();
  }
  const std::string dir = (std::filesystem::path(o.dossier.out) / f.folder).string();
  out << fmt::format("{} alternatives, {} feasible, {} on the Pareto front\n", f.x.alts.size(), feasible,
                     front);
  std::size_t rank = 0;
  for (const std::size_t i : f.x.order) {
    const auto& a = f.x.alts[i];
    if (!a.feasible || rank >= 5) break;
    out << printable(
        fmt::format("  {}. {} {}{}\n", ++rank, a.id, a.description(), a.on_front() ? " (front)" : ""));
  }
  out << fmt::format(
      "wrote {}/alternatives.csv, explore.json, dossier.pdf ({} pages){}\n", printable(dir), f.pages,
      o.dossiers ? fmt::format(" and the dossiers of the top {}", std::min<std::size_t>(o.dossiers, feasible))
                 : "");
}

}  // namespace hstcad::app
