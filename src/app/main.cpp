// hstcad: from a hydraulic drive's requirements to a reviewable design dossier.
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "app/batch.hpp"
#include "app/catalogue_cmd.hpp"
#include "app/commands.hpp"
#include "app/compare_cmd.hpp"
#include "app/explore.hpp"
#include "app/index.hpp"
#include "app/init_cmd.hpp"
#include "app/output.hpp"
#include "core/error.hpp"
#include "core/memory.hpp"
#include "core/strings.hpp"
#include "core/version.hpp"

namespace {

constexpr const char* exit_codes_help =
    "Exit codes: 0 ok, 1 bad input (case, catalogue or option), 2 no feasible design,\n"
    "3 output error, 4 internal error; 130 or 143 when stopped by SIGINT or SIGTERM\n"
    "(previous outputs intact, no temporary files left; batch and index: the cases and\n"
    "explorations finished before it are new). A stop after the output is in place exits 0.";

/// SIGINT and SIGTERM are blocked in every thread and taken by one thread with sigwait, which
/// removes the staging directories of writes in progress and exits with 128 + the signal: an
/// interrupted run leaves the previous outputs as they were and no temporary behind.
void handle_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    int sig = 0;
    if (sigwait(&set, &sig) == 0) {
      // The output already in place (its previous contents being removed): the run is done.
      const bool done = hstcad::app::remove_staging();
      std::_Exit(done ? 0 : 128 + sig);
    }
  }).detach();
}

/// The options of every command that writes dossiers: the catalogue directory, a template over the
/// default one, and the PNG resolution (the template's unless given).
void add_rendering_options(CLI::App* cmd, hstcad::app::dossier_options& o) {
  o.catalogues = hstcad::app::default_catalogues();
  o.templates_dir = hstcad::app::default_templates();
  cmd->add_option("--catalogues", o.catalogues, "catalogue directory")->capture_default_str();
  cmd->add_option("--template", o.template_path, "template over templates/default.toml");
  cmd->add_option("--png-dpi", o.png_dpi, "resolution of the PNG pages (default: the template's, 150)")
      ->check(CLI::Validator(
          [](const std::string& v) -> std::string {
            // CLI::Range lets NaN through (every comparison with it is false).
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            if (v.empty() || *end != '\0' || !std::isfinite(x) || x < 30 || x > 600)
              return "must be a number in [30, 600]";
            return "";
          },
          "[30 - 600]"));
}

/// A subcommand: its node in the command line, and its action, run when it was given, which
/// returns the exit code. The options it fills live as long as the action.
struct command {
  CLI::App* cli = nullptr;
  std::function<int()> run;
};

/// `hstcad design CASE`: the components and the pressure losses of one case.
command add_design(CLI::App& app) {
  auto dopt = std::make_shared<hstcad::app::design_options>();
  auto sweep = std::make_shared<std::string>();
  dopt->catalogues = hstcad::app::default_catalogues();
  auto* design =
      app.add_subcommand("design", "select the components and tabulate the pressure losses of a case");
  design->add_option("case", dopt->case_path, "case file (TOML)")->required();
  design->add_option("--catalogues", dopt->catalogues, "catalogue directory")->capture_default_str();
  design->add_option("--out", dopt->out, "output root; results go to OUT/<case>/")->capture_default_str();
  design->add_option("--viscosity-sweep", *sweep, "sweep the oil viscosity, e.g. \"20 cSt:100 cSt:9\"");
  design->footer(exit_codes_help);
  return {design, [dopt, sweep] {
            if (!sweep->empty()) dopt->sweep = *sweep;
            hstcad::app::run_design(*dopt, std::cout);
            return 0;
          }};
}

/// Two cases of the same name would replace each other's OUT/<case>/: refused before any work.
void check_distinct_names(const std::vector<std::string>& cases, const std::string& out) {
  std::map<std::string, std::string> names;
  hstcad::problem_list p;
  for (const auto& c : cases) {
    const std::string stem = std::filesystem::path(c).stem().string();
    if (auto [it, fresh] = names.emplace(stem, c); !fresh)
      p.add({c, 0, 0}, "", "",
            fmt::format("two cases named \"{}\" ({} too): {}/{}/ cannot hold both", stem, it->second, out,
                        stem));
  }
  p.throw_if_any();
}

/// `hstcad dossier CASE...`: every case is attempted; the exit code is the worst of them.
command add_dossier(CLI::App& app) {
  using hstcad::exit_code;
  auto xopt = std::make_shared<hstcad::app::dossier_options>();
  auto dossier_cases = std::make_shared<std::vector<std::string>>();
  auto* dossier = app.add_subcommand(
      "dossier", "write the design dossier of each case: PDF, PNG pages, SVG figures and the results files");
  dossier->add_option("cases", *dossier_cases, "case files (TOML)")->required();
  dossier->add_option("--out", xopt->out, "output root; each dossier goes to OUT/<case>/")
      ->capture_default_str();
  add_rendering_options(dossier, *xopt);
  dossier->add_flag(
      "--date-today", xopt->date_today,
      "date the dossier by the clock when neither the case, the template nor SOURCE_DATE_EPOCH does");
  dossier->footer(exit_codes_help);
  return {dossier, [xopt, dossier_cases] {
            check_distinct_names(*dossier_cases, xopt->out);
            int worst = 0;
            for (const auto& c : *dossier_cases) {
              xopt->case_path = c;
              try {
                hstcad::app::run_dossier(*xopt, std::cout);
              } catch (const hstcad::input_error& e) {
                std::cerr << hstcad::printable(e.what()) << '\n';
                worst = std::max(worst, static_cast<int>(exit_code::bad_input));
              } catch (const hstcad::infeasible_error& e) {
                std::cerr << "hstcad: " << c << ": no feasible design: " << hstcad::printable(e.what())
                          << '\n';
                worst = std::max(worst, static_cast<int>(exit_code::infeasible));
              } catch (const hstcad::output_error& e) {
                std::cerr << "hstcad: " << hstcad::printable(e.what()) << '\n';
                worst = std::max(worst, static_cast<int>(exit_code::output));
              }
            }
            return worst;
          }};
}

/// `hstcad simulate CASE`: the step responses of a closed-circuit HST.
command add_simulate(CLI::App& app) {
  auto sopt = std::make_shared<hstcad::app::simulate_options>();
  auto step = std::make_shared<std::string>();
  sopt->catalogues = hstcad::app::default_catalogues();
  auto* simulate = app.add_subcommand(
      "simulate",
      "design the case, then simulate its HST's step responses with and without pressure compensation");
  simulate->add_option("case", sopt->case_path, "case file (TOML) of a closed-circuit HST")->required();
  simulate->add_option("--catalogues", sopt->catalogues, "catalogue directory")->capture_default_str();
  simulate->add_option("--out", sopt->out, "output root; results go to OUT/<case>/")->capture_default_str();
  simulate->add_option("--step", *step, "step size T, e.g. \"1ms\" (default: the case's, else 1 ms)");
  simulate->footer(exit_codes_help);
  return {simulate, [sopt, step] {
            if (!step->empty()) sopt->step = *step;
            hstcad::app::run_simulate(*sopt, std::cout);
            return 0;
          }};
}

/// `hstcad batch DIR|CASE...`: every case in parallel, with an archive index.
command add_batch(CLI::App& app) {
  auto bopt = std::make_shared<hstcad::app::batch_options>();
  auto* batch = app.add_subcommand(
      "batch", "write the dossier of every case of directories or files, in parallel, with an archive index");
  batch->add_option("inputs", bopt->inputs, "case files or directories of them (*.toml)")->required();
  batch->add_option("--out", bopt->dossier.out, "output root: OUT/<case>/, OUT/index.csv, OUT/index.pdf")
      ->capture_default_str();
  add_rendering_options(batch, bopt->dossier);
  batch->add_option("-j,--jobs", bopt->jobs, "cases in parallel (default: the cores)")
      ->check(CLI::Range(1u, 256u));
  batch->add_flag("--force", bopt->force, "render every case, also those whose inputs did not change");
  auto shard = std::make_shared<std::string>();
  CLI::Option* shard_given =
      batch->add_option("--shard", *shard,
                        "K/N: only shard K (from 0) of N, the cases at K, K+N, ... of the sorted names; no "
                        "index (then: hstcad index OUT)");
  batch->footer(exit_codes_help);
  return {batch, [bopt, shard, shard_given] {
            // Given, even empty: parsed (--shard "" is refused, not a run without shards).
            if (shard_given->count() > 0) bopt->shard = hstcad::app::parse_shard(*shard);
            const bool tty = ::isatty(STDERR_FILENO) == 1;
            const auto entries = hstcad::app::run_batch(*bopt, tty ? std::cerr : std::cout, tty);
            int worst = 0, failed = 0;
            for (const auto& e : entries) {
              worst = std::max(worst, e.code);
              failed += e.status == "failed";
            }
            if (bopt->shard)
              std::cout << fmt::format(
                  "shard {}/{}: {} cases, {} failed; record: {}/{}/batch.{}-of-{}.json; "
                  "the index: hstcad index {} once every shard has run\n",
                  bopt->shard->k, bopt->shard->n, entries.size(), failed, bopt->dossier.out,
                  hstcad::app::shard_records_dir, bopt->shard->k, bopt->shard->n, bopt->dossier.out);
            else
              std::cout << entries.size() << " cases, " << failed << " failed; index: " << bopt->dossier.out
                        << "/index.csv, " << bopt->dossier.out << "/index.pdf\n";
            return worst;
          }};
}

/// `hstcad compare CASE_A CASE_B`: two designs of one task side by side.
command add_compare(CLI::App& app) {
  auto popt = std::make_shared<hstcad::app::compare_options>();
  auto* compare = app.add_subcommand(
      "compare",
      "write one dossier setting two designs of the same task side by side (cf. thesis Table 5.1)");
  compare->add_option("case_a", popt->case_a, "case file of design A (TOML)")->required();
  compare->add_option("case_b", popt->case_b, "case file of design B (TOML)")->required();
  compare->add_option("--out", popt->common.out, "output root; the comparison goes to OUT/<a>-vs-<b>/")
      ->capture_default_str();
  compare->add_option("--name", popt->name, "folder under OUT instead of <a>-vs-<b>");
  add_rendering_options(compare, popt->common);
  compare->add_flag(
      "--date-today", popt->common.date_today,
      "date the comparison by the clock when neither case, the template nor SOURCE_DATE_EPOCH does");
  compare->footer(exit_codes_help);
  return {compare, [popt] {
            hstcad::app::run_compare(*popt, std::cout);
            return 0;
          }};
}

/// `hstcad explore CASE`: every combination of the case's [explore] lists designed, simulated and ranked.
command add_explore(CLI::App& app) {
  auto eopt = std::make_shared<hstcad::app::explore_options>();
  auto* explore = app.add_subcommand(
      "explore",
      "design, simulate and rank every alternative of a case's [explore] table (the Pareto front)");
  explore->footer(exit_codes_help);
  explore->add_option("case", eopt->dossier.case_path, "case file (TOML) with an [explore] table")
      ->required();
  explore->add_option("--out", eopt->dossier.out, "output root; the exploration goes to OUT/<case>-explore/")
      ->capture_default_str();
  add_rendering_options(explore, eopt->dossier);
  explore->add_option("-j,--jobs", eopt->jobs, "alternatives in parallel (default: the cores)")
      ->check(CLI::Range(1u, 256u));
  explore
      ->add_option("--dossiers", eopt->dossiers,
                   "also write the dossier of the top N into OUT/<case>-explore/<alt>/")
      ->check(CLI::Range(0u, hstcad::app::max_explore_dossiers));
  explore->add_flag(
      "--date-today", eopt->dossier.date_today,
      "date the dossiers by the clock when neither the case, the template nor SOURCE_DATE_EPOCH does");
  auto shard = std::make_shared<std::string>();
  CLI::Option* shard_given =
      explore->add_option("--shard", *shard,
                          "K/N: only the alternatives a(K+1), a(K+1+N), ... of shard K (from 0) of N, "
                          "recorded for hstcad index OUT, which ranks them and writes the outputs");
  return {explore, [eopt, shard, shard_given] {
            if (shard_given->count() == 0) return (hstcad::app::run_explore(*eopt, std::cout), 0);
            const auto s = hstcad::app::parse_shard(*shard);
            const auto r = hstcad::app::run_explore_shard(*eopt, s);
            std::cout << fmt::format(
                "shard {}/{}: {} of {} alternatives evaluated, {} feasible; record: {}/{}/{}; the outputs: "
                "hstcad index {} once every shard has run\n",
                s.k, s.n, r.evaluated, r.count, r.feasible, eopt->dossier.out, hstcad::app::shard_records_dir,
                r.record, eopt->dossier.out);
            return 0;
          }};
}

/// `hstcad index OUT`: the index and the explorations of a sharded run, from its shards' records.
command add_index(CLI::App& app) {
  auto iopt = std::make_shared<hstcad::app::index_options>();
  auto* index = app.add_subcommand(
      "index",
      "after the shards of a run (--shard K/N): write OUT/index.csv, OUT/index.pdf and each exploration's "
      "outputs from their records, as one run without --shard does");
  index->add_option("out", iopt->out, "the output root the shards wrote into")->required();
  index
      ->add_option("-j,--jobs", iopt->jobs, "threads rendering an exploration's dossier (default: the cores)")
      ->check(CLI::Range(1u, 256u));
  index->footer(exit_codes_help);
  return {index, [iopt] {
            const auto r = hstcad::app::run_index(*iopt);
            for (const auto& f : r.explorations)
              std::cout << hstcad::printable(fmt::format("wrote {}/{}/ from its shards\n", iopt->out, f));
            if (r.batch)
              std::cout << fmt::format(
                  "{} cases, {} failed{}; index: {}/index.csv, {}/index.pdf\n", r.cases, r.failed,
                  r.from_records ? "" : " (the case folders, no shard records)", iopt->out, iopt->out);
            return r.worst;
          }};
}

/// `hstcad init cylinder|hst [FILE]`: a commented case file to start from.
command add_init(CLI::App& app) {
  auto iopt = std::make_shared<hstcad::app::init_options>();
  auto* init = app.add_subcommand("init", "write a commented case file to start from: cylinder or hst");
  init->add_option("kind", iopt->kind, "cylinder (open circuit, differential cylinder) or hst (closed HST)")
      ->required();
  init->add_option("file", iopt->file, "the case file to write (default: print to stdout)");
  init->add_flag("--force", iopt->force, "replace FILE if it exists");
  init->footer(exit_codes_help);
  return {init, [iopt] {
            hstcad::app::run_init(*iopt, std::cout);
            return 0;
          }};
}

/// `hstcad catalogue check|list`: the catalogue files checked, or one family listed.
command add_catalogue(CLI::App& app) {
  auto* catalogue = app.add_subcommand("catalogue", "check the catalogue files or list a family as a table");
  catalogue->require_subcommand(1);
  catalogue->footer(exit_codes_help);
  auto copt = std::make_shared<hstcad::app::catalogue_check_options>();
  copt->dir = hstcad::app::default_catalogues();
  auto* catalogue_check = catalogue->add_subcommand(
      "check", "validate the seven catalogue files of DIR and report every problem of every file at once");
  catalogue_check->add_option("dir", copt->dir, "catalogue directory")->capture_default_str();
  catalogue_check->footer(exit_codes_help);
  auto lopt = std::make_shared<hstcad::app::catalogue_list_options>();
  lopt->catalogues = hstcad::app::default_catalogues();
  auto* catalogue_list = catalogue->add_subcommand("list", "print a catalogue family as a table");
  catalogue_list
      ->add_option("family", lopt->family,
                   "cylinders, motors, pumps, directional_valves, relief_valves, filters or pipes")
      ->required();
  catalogue_list->add_option("--catalogues", lopt->catalogues, "catalogue directory")->capture_default_str();
  catalogue_list
      ->add_option("--where", lopt->where,
                   "keep the rows where COLUMN OP VALUE holds, e.g. \"pressure>=250 bar\", "
                   "\"type==vane\"; OP: >=, <=, >, <, ==, !=; COLUMN: a header name or a word of "
                   "one; repeat to combine (and)")
      ->allow_extra_args(false);
  catalogue_list->footer(exit_codes_help);
  return {catalogue, [catalogue_check, copt, lopt] {
            // Catalogue cells reach the terminal: control characters (ESC, BEL) are printed escaped.
            std::ostringstream text;
            const auto flush = [&] { std::cout << hstcad::printable(text.str()) << std::flush; };
            try {
              if (*catalogue_check)
                hstcad::app::run_catalogue_check(*copt, text);
              else
                hstcad::app::run_catalogue_list(*lopt, text);
            } catch (...) {
              flush();
              throw;
            }
            flush();
            return 0;
          }};
}

}  // namespace

int main(int argc, char** argv) {
  using hstcad::exit_code;
  handle_signals();
  CLI::App app{hstcad::tool_and_version() +
               " — computer-aided design of hydrostatic transmissions and hydraulic circuits"};
  app.footer(exit_codes_help);
  app.set_version_flag("--version", hstcad::tool_and_version());
  app.require_subcommand(1);
  // In the order --help lists them.
  const std::vector<command> commands{add_design(app), add_dossier(app), add_simulate(app),
                                      add_batch(app),  add_compare(app), add_explore(app),
                                      add_index(app),  add_init(app),    add_catalogue(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : static_cast<int>(exit_code::bad_input);
  }

  try {
    for (const command& c : commands)
      if (*c.cli) {
        // batch and index publish one case or exploration after another; every other command
        // publishes its output as its last step, and an interrupt after that exits 0.
        const std::string name = c.cli->get_name();
        if (name != "batch" && name != "index") hstcad::app::publish_is_last_step();
        // Under an address-space limit, the renderer's share is kept free while the runs
        // allocate their samples: they run out first, as a clean exit 3 (issue 25).
        if (name == "dossier" || name == "compare" || name == "explore" || name == "batch" || name == "index")
          hstcad::keep_for_rendering(hstcad::rendering_address_space(hstcad::app::render_threads(0)));
        return c.run();
      }
    return 0;
  } catch (const hstcad::input_error& e) {
    std::cerr << hstcad::printable(e.what()) << '\n';
    return static_cast<int>(exit_code::bad_input);
  } catch (const hstcad::infeasible_error& e) {
    std::cerr << "hstcad: no feasible design: " << hstcad::printable(e.what()) << '\n';
    return static_cast<int>(exit_code::infeasible);
  } catch (const hstcad::output_error& e) {
    std::cerr << "hstcad: " << hstcad::printable(e.what()) << '\n';
    return static_cast<int>(exit_code::output);
  } catch (const std::bad_alloc&) {
    // A resource the machine did not give, as a full disk is (exit 3), not an internal error.
    std::cerr << "hstcad: out of memory: the run needs more memory than the process may have (ulimit -v, "
                 "the machine); a larger [dynamics] step or shorter scenario durations need less\n";
    return static_cast<int>(exit_code::output);
  } catch (const std::system_error& e) {
    // A thread the system would not start (EAGAIN: a limit on memory or on processes) is a resource
    // it did not give, as memory is.
    if (e.code() == std::errc::resource_unavailable_try_again) {
      std::cerr << "hstcad: out of resources: cannot start a thread (" << hstcad::printable(e.what())
                << "); the process's limits on memory (ulimit -v) or processes (ulimit -u) are too small\n";
      return static_cast<int>(exit_code::output);
    }
    std::cerr << "hstcad: internal error: " << hstcad::printable(e.what()) << '\n';
    return static_cast<int>(exit_code::internal);
  } catch (const std::exception& e) {
    std::cerr << "hstcad: internal error: " << hstcad::printable(e.what()) << '\n';
    return static_cast<int>(exit_code::internal);
  }
}
