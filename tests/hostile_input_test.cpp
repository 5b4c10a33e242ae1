// Input a careless user or an attacker may give (issue 13): case names that would write outside
// the output root or over the batch index, bytes that are not UTF-8, values no drive has, more
// work than any real case needs, inputs that are not regular files, and text that would be a
// formula in a spreadsheet or drive a terminal. Each is a clear error (exit 1) or handled; none is
// an internal error (exit 4), and nothing is written outside --out.
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>

#include "core/strings.hpp"
#include "support.hpp"

using namespace hstcad::test;
using Catch::Matchers::Contains;

namespace {

/// A copy of the bundled catalogues in `dir`, with `family`.csv's text changed by `change`.
template <class F>
fs::path catalogues_with(const fs::path& dir, const std::string& family, F change) {
  const fs::path c = dir / "catalogues";
  fs::create_directories(c);
  for (const auto& e : fs::directory_iterator(HSTCAD_CATALOGUES)) fs::copy(e.path(), c / e.path().filename());
  write(c / (family + ".csv"), change(read(c / (family + ".csv"))));
  return c;
}

}  // namespace

// --- Writing outside the output root -------------------------------------------------------------

TEST_CASE(
    "a case named ...toml is refused by design, simulate, dossier and batch, and nothing is written beside "
    "--out") {
  temp_dir t;
  const auto cases = t.path / "cases";
  fs::create_directories(cases);
  const auto dots = cases / "...toml";
  write(dots, read(example("hst-design1.toml")));
  const auto out = t.path / "a" / "out";
  for (const std::string cmd : {"design", "simulate", "dossier", "batch"}) {
    INFO(cmd);
    const auto r = run(cmd + " " + q(dots) + " --out " + q(out));
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK_THAT(r.output,
               Contains(dots.string() + ": the case's name \"..\" (the file name without .toml) names its "
                                        "folder under --out; the name starts with \".\""));
    CHECK_FALSE(fs::exists(t.path / "a"));
  }
}

TEST_CASE("two cases of the same name in one dossier call are refused before either is written") {
  temp_dir t;
  fs::create_directories(t.path / "a");
  fs::create_directories(t.path / "b");
  fs::copy_file(example("ex1-cylinder.toml"), t.path / "a" / "x.toml");
  fs::copy_file(example("hst-design1.toml"), t.path / "b" / "x.toml");
  const auto r = run("dossier " + q(t.path / "a" / "x.toml") + " " + q(t.path / "b" / "x.toml") + " --out " +
                     q(t.path / "out") + " --png-dpi 30");
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains((t.path / "b" / "x.toml").string() + ": two cases named \"x\""));
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE("a case named like the batch index and an empty --out are refused") {
  temp_dir t;
  for (const char* name : {"index.pdf.toml", "index.csv.toml"}) {
    const auto c = t.path / name;
    fs::copy_file(example("ex1-cylinder.toml"), c);
    for (const std::string cmd : {"batch", "dossier", "design"}) {
      INFO(cmd << " " << name);
      const auto r =
          run(cmd + " " + q(c) + " --out " + q(t.path / "out") + (cmd == "design" ? "" : " --png-dpi 30"));
      CHECK(r.code == 1);
      CHECK_THAT(r.output, Contains("the name is that of the batch index"));
    }
  }
  CHECK_FALSE(fs::exists(t.path / "out"));
  // --out '' would write into the working folder.
  const auto r = sh("cd " + q(t.path) + " && " + HSTCAD_BINARY + " design " + example("ex1-cylinder.toml") +
                    " --out ''");
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains("command line: --out: \"\": the output root must name a folder"));
  CHECK_FALSE(fs::exists(t.path / "ex1-cylinder"));
}

// --- No internal error from user input ---------------------------------------------------------------

TEST_CASE(
    "a catalogue cell with an overlong form or a surrogate is refused at its line by catalogue check and "
    "design") {
  for (const std::string& bad :
       {std::string("\xC0\xAF"), std::string("\xED\xA0\x80"), std::string("\xF4\x90\x80\x80")}) {
    temp_dir t;
    const auto cat = catalogues_with(t.path, "pumps", [&](std::string s) {
      return edit(s, "Appendix D pump file block 2 row 6;", "Appendix D " + bad + ";");
    });
    const auto c = run("catalogue check " + q(cat));
    INFO(c.output);
    CHECK(c.code == 1);
    CHECK_THAT(c.output, Contains((cat / "pumps.csv").string() + ":24: the file is not UTF-8 text"));
    const auto d = run("design " + example("ex1-cylinder.toml") + " --catalogues " + q(cat) + " --out " +
                       q(t.path / "out"));
    INFO(d.output);
    CHECK(d.code == 1);
    CHECK_FALSE(fs::exists(t.path / "out"));
  }
}

TEST_CASE("a case path or --catalogues path that is not UTF-8 is an option error, not an internal error") {
  temp_dir t;
  const auto dir = t.path / "caf\xE9";
  fs::create_directories(dir);
  fs::copy_file(example("ex1-cylinder.toml"), dir / "ex1-cylinder.toml");
  const auto r = run("design " + q(dir / "ex1-cylinder.toml") + " --out " + q(t.path / "out"));
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains("command line: case file: \"" + (t.path / "caf\\xE9").string()));
  CHECK_THAT(r.output, Contains("the path is not valid UTF-8"));
  fs::copy(HSTCAD_CATALOGUES, dir / "catalogues");
  const auto c = run("design " + example("ex1-cylinder.toml") + " --catalogues " + q(dir / "catalogues") +
                     " --out " + q(t.path / "out"));
  INFO(c.output);
  CHECK(c.code == 1);
  CHECK_THAT(c.output, Contains("command line: --catalogues: "));
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE("the option --png-dpi refuses nan, inf and out-of-range values") {
  temp_dir t;
  for (const char* v : {"nan", "inf", "-nan", "29", "601", "1e400"}) {
    INFO(v);
    const auto r =
        run("dossier " + example("ex1-cylinder.toml") + " --out " + q(t.path / "out") + " --png-dpi " + v);
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK_THAT(r.output, Contains("--png-dpi"));
  }
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE(
    "a dynamics volume of 1e-300 m3 and a system pressure of 1e-320 bar are outside their physical ranges") {
  temp_dir t;
  const std::string text = read(example("hst-design1.toml"));
  const auto v = t.path / "v.toml";
  write(v, edit(text, "volume = \"1.209e-3 m3\"", "volume = \"1e-300 m3\""));
  const auto a = run("simulate " + q(v) + " --out " + q(t.path / "out"));
  INFO(a.output);
  CHECK(a.code == 1);
  CHECK_THAT(a.output, Contains(v.string() + ":" + std::to_string(line_of(read(v), "volume = \"1e-300")) +
                                ":10: dynamics.volume: \"1e-300 m3\": must lie in [1e-06 m3, 10 m3]"));
  const auto p = t.path / "p.toml";
  write(p, edit(text, "system_pressure = \"120 bar\"", "system_pressure = \"1e-320 bar\""));
  const auto b = run("design " + q(p) + " --out " + q(t.path / "out"));
  INFO(b.output);
  CHECK(b.code == 1);
  CHECK_THAT(b.output, Contains("case.system_pressure: \"1e-320 bar\": must lie in [1 bar, 1000 bar]"));
  // A range open at zero refuses a denormal too, naming the smallest value it takes.
  const auto l = t.path / "l.toml";
  write(l, edit(text, "speed = \"1450 rpm\"", "speed = \"1e-310 rpm\""));
  const auto c = run("design " + q(l) + " --out " + q(t.path / "out"));
  INFO(c.output);
  CHECK(c.code == 1);
  CHECK_THAT(
      c.output,
      Contains("pump.speed: \"1e-310 rpm\": must lie in (0 rpm, 20000 rpm] and be at least 2e-08 rpm"));
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE(
    "in-range dynamics inputs whose discretised model overflows are an input error naming every parameter") {
  // Each value lies inside its key's range; together they give poles of order 1e10 1/s with a
  // step of 1 s: the matrix exponential of eq. C.2 is not finite. (Found by a search over the
  // corners of the [dynamics] ranges.) The step-size rule would refuse T too, but the model
  // cannot be analysed to know its poles.
  temp_dir t;
  std::string text = read(example("hst-design1.toml"));
  text = text.substr(0, text.find("[dynamics]")) +
         "[dynamics]\noperating_speed = \"16 rad/s\"\noil_bulk_modulus = \"1.38e9 Pa\"\nrelief_setting = "
         "\"120 bar\"\n"
         "inertia = \"1e-6 kg*m2\"\nviscous_friction = \"0 N*m*s/rad\"\ndisplacement = \"1e-14 m3/rad\"\n"
         "mechanical_efficiency = 1e-12\nvolumetric_efficiency = 1\nbulk_modulus = \"0.1 Pa\"\nvolume = "
         "\"1e-6 m3\"\n"
         "kq = \"1 m3/(rad*s)\"\nks = \"1e-9 rad/A\"\ntau_p = \"1e-10 s\"\nkp = \"1e-3 rad/Pa\"\nstep = \"1 "
         "s\"\n";
  const auto f = t.path / "overflow.toml";
  write(f, text);
  for (const std::string& cmd : {std::string("simulate"), std::string("dossier --png-dpi 30")}) {
    const auto r = run(cmd + " " + q(f) + " --out " + q(t.path / "out"));
    INFO(r.output);
    CHECK(r.code == 1);
    CHECK_THAT(
        r.output,
        Contains(f.string() + ":" + std::to_string(line_of(text, "[dynamics]")) +
                 ":1: dynamics: the dynamic model cannot be built or discretised with J = 1e-06 kg*m2"));
    CHECK_THAT(r.output, Contains("K_p = 0.001 rad/Pa, T = 1 s"));
    CHECK_THAT(r.output, Contains("the inputs are out of physical proportion to each other"));
    CHECK_THAT(r.output, !Contains(".cpp"));  // the check's message, not its source line
    CHECK_FALSE(fs::exists(t.path / "out"));
  }
}

TEST_CASE(
    "a pump row with a current of 1e-310 A is reported at its catalogue line, not as a case-file error") {
  temp_dir t;
  const auto cat = catalogues_with(t.path, "pumps", [](std::string s) {
    return edit(s, "PV-AX-SW-10,axial_piston,variable,swash_plate,10,5000,350,0.93,0.92,15,0.2,0.6,",
                "PV-AX-SW-10,axial_piston,variable,swash_plate,10,5000,350,0.93,0.92,15,0.2,1e-310,");
  });
  const auto r = run("simulate " + example("hst-design1.toml") + " --catalogues " + q(cat) + " --out " +
                     q(t.path / "out"));
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains((cat / "pumps.csv").string() +
                                ":52: control_current_max_a: 1e-310: a value other than 0 "
                                "must be at least 1e-15"));
}

TEST_CASE("a step of 1e-300 s given with --step is an error of the option, not of the case file") {
  temp_dir t;
  const auto r =
      run("simulate " + example("hst-design1.toml") + " --out " + q(t.path / "out") + " --step '1e-300 s'");
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains("command line: --step: \"1e-300 s\": must lie in [1 us, 1 s]"));
  CHECK_THAT(r.output, !Contains("hst-design1.toml:"));
}

// --- Bounded work -------------------------------------------------------------------------------------

TEST_CASE("a case with more than 100 scenarios is refused at the array before any run") {
  temp_dir t;
  std::string text = read(example("hst-design1.toml"));
  for (int i = 0; i < 10000; ++i) text += "\n[[dynamics.scenario]]\ncurrent = \"10 %\"\n";
  const auto c = t.path / "many.toml";
  write(c, text);
  const auto start = std::chrono::steady_clock::now();
  const auto r = run("dossier " + q(c) + " --out " + q(t.path / "out") + " --png-dpi 30");
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains("dynamics.scenario: 10000 scenarios: a case has at most 100 scenarios"));
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(10));
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE("a catalogue family of more than 10 000 rows is refused at the first row past the limit") {
  temp_dir t;
  const auto cat = catalogues_with(t.path, "pipes", [](std::string s) {
    // The first row, its id replaced: ten thousand and one more rows.
    const auto first = s.find('\n') + 1;
    const std::string rest = s.substr(first, s.find('\n', first) + 1 - first);
    const std::string tail = rest.substr(rest.find(','));
    if (s.back() != '\n') s += '\n';
    for (int i = 0; i < 10001; ++i) s += "X" + std::to_string(i) + tail;
    return s;
  });
  const auto r = run("design " + example("ex1-cylinder.toml") + " --catalogues " + q(cat) + " --out " +
                     q(t.path / "out"));
  INFO(r.output.substr(0, 2000));
  CHECK(r.code == 1);
  CHECK_THAT(r.output,
             Contains("pipes.csv:10002: more than 10000 rows; a catalogue family is at most 10000 rows"));
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE("a dossier of more than 500 pages is refused before its pages are rendered") {
  // 80 000 comment lines (160 kB, under the 1 MiB limit): the appendix prints the case file line
  // for line, some 960 pages.
  temp_dir t;
  std::string text = read(example("ex1-cylinder.toml"));
  for (int i = 0; i < 80000; ++i) text += "#\n";
  const auto file = t.path / "ex1-cylinder.toml";
  write(file, text);
  const auto start = std::chrono::steady_clock::now();
  const auto r = run("dossier " + q(file) + " --out " + q(t.path / "out") + " --png-dpi 30");
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains("ex1-cylinder: the dossier would have "));
  CHECK_THAT(r.output, Contains("pages; a dossier has at most 500 pages"));
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(60));
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE(
    "a catalogue family of 10 000 rows gives a dossier of a few pages: the alternatives list 40 and count "
    "the rest") {
  temp_dir t;
  const auto cat = catalogues_with(t.path, "pipes", [](std::string s) {
    while (!s.empty() && s.back() == '\n') s.pop_back();
    const std::string last = s.substr(s.rfind('\n') + 1);
    const std::string tail = last.substr(last.find(','));
    s += '\n';
    for (int i = 0; i < 9980; ++i) s += "X" + std::to_string(i) + tail + "\n";
    return s;
  });
  const auto start = std::chrono::steady_clock::now();
  const auto r = run("dossier " + example("ex1-cylinder.toml") + " --catalogues " + q(cat) + " --out " +
                     q(t.path / "out") + " --png-dpi 30");
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(60));
  std::size_t pages = 0;
  for (const auto& e : fs::directory_iterator(t.path / "out" / "ex1-cylinder"))
    pages += e.path().extension() == ".png";
  CHECK(pages < 30);
}

TEST_CASE(
    "a FIFO as the case file that nobody writes is refused after 10 s, and a FIFO in the output tree does "
    "not hang batch") {
  temp_dir t;
  const auto fifo = t.path / "pipe.toml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const auto start = std::chrono::steady_clock::now();
  const auto r = run("design " + q(fifo) + " --out " + q(t.path / "out"));
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains(fifo.string() +
                                ": the case file is not a regular file and gave no end of file within 10 s"));
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(20));

  // A first batch, then a FIFO in place of its inputs.sha256: the re-run renders the case again.
  const auto out = t.path / "out";
  const std::string batch = "batch " + example("ex1-cylinder.toml") + " --out " + q(out) + " --png-dpi 30";
  REQUIRE(run(batch).code == 0);
  fs::remove(out / "ex1-cylinder" / "inputs.sha256");
  REQUIRE(::mkfifo((out / "ex1-cylinder" / "inputs.sha256").c_str(), 0600) == 0);
  const auto b = sh("timeout 60 " + std::string(HSTCAD_BINARY) + " " + batch);
  INFO(b.output);
  CHECK(b.code == 0);
  CHECK_THAT(b.output, Contains("ex1-cylinder: written"));
  CHECK(fs::is_regular_file(fs::symlink_status(out / "ex1-cylinder" / "inputs.sha256")));
}

// --- Output that cannot be turned against the user ------------------------------------------------

TEST_CASE("index.csv cells a spreadsheet would read as formulas start with a quote") {
  temp_dir t;
  const auto c = t.path / "@SUM(1+1).toml";
  fs::copy_file(example("ex1-cylinder.toml"), c);
  const auto r = run("batch " + q(c) + " --out " + q(t.path / "out") + " --png-dpi 30");
  INFO(r.output);
  REQUIRE(r.code == 0);
  const std::string csv = read(t.path / "out" / "index.csv");
  CHECK_THAT(csv, Contains("\n\"'@SUM(1+1)\",written,"));
  CHECK_THAT(csv, !Contains("\n@SUM"));
}

TEST_CASE("control characters in catalogue ids reach the terminal escaped") {
  temp_dir t;
  const auto cat = catalogues_with(
      t.path, "pumps", [](std::string s) { return edit(s, "PF-VN-63,vane", "PF-VN-63\x1b[2J\x07,vane"); });
  const auto d = run("design " + example("ex1-cylinder.toml") + " --catalogues " + q(cat) + " --out " +
                     q(t.path / "out"));
  INFO(d.output);
  CHECK(d.code == 0);
  CHECK_THAT(d.output, Contains("PF-VN-63\\x1B[2J\\x07"));
  CHECK(d.output.find('\x1b') == std::string::npos);
  CHECK(d.output.find('\x07') == std::string::npos);
  const auto l = run("catalogue list pumps --catalogues " + q(cat));
  CHECK(l.code == 0);
  CHECK(l.output.find('\x1b') == std::string::npos);
}

TEST_CASE("a catalogue id of more than 64 characters is refused at its line, not blamed on the template") {
  // Issue 25: a 120-character pump id made every dossier fail with "templates/default.toml: ...
  // fall outside the page"; the id is the catalogue's, and the rule is now the catalogue's.
  temp_dir t;
  const std::string long_id = "PV-AX-BA-28.1" + std::string(107, 'X');
  const auto cat = catalogues_with(t.path, "pumps",
                                   [&](std::string s) { return edit(s, "PV-AX-BA-28.1,", long_id + ","); });
  const auto r = run("dossier " + example("hst-design2.toml") + " --catalogues " + q(cat) + " --out " +
                     q(t.path / "out"));
  INFO(r.output);
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains("pumps.csv:"));
  CHECK_THAT(r.output, Contains("an id is at most 64 characters (this one has 120)"));
  CHECK_THAT(r.output, !Contains("default.toml"));
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE("ids of 64 wide characters in every family give a dossier whose titles wrap on the page") {
  // The longest id allowed, of the widest letter, for every row of every family: the component
  // titles ("Motor <id>") wrap instead of running off the page, which the layout check refuses.
  temp_dir t;
  const fs::path c = t.path / "catalogues";
  fs::create_directories(c);
  for (const auto& e : fs::directory_iterator(HSTCAD_CATALOGUES)) {
    std::istringstream in(read(e.path()));
    std::string out, line;
    std::size_t row = 0;
    for (bool header = true; std::getline(in, line); header = false) {
      if (!header && !line.empty() && line[0] != '#') {
        const std::string id = std::to_string(++row) + "-" + line.substr(0, line.find(','));
        line = (id + std::string(64, 'W')).substr(0, 64) + line.substr(line.find(','));
      }
      out += line + "\n";
    }
    write(c / e.path().filename(), out);
  }
  const auto r = run("dossier " + example("hst-design1.toml") + " --png-dpi 30 --catalogues " + q(c) +
                     " --out " + q(t.path / "out"));
  INFO(r.output);
  CHECK(r.code == 0);
  CHECK(fs::exists(t.path / "out" / "hst-design1" / "dossier.pdf"));
}

TEST_CASE("the helpers: strict UTF-8, printable text, spreadsheet-safe cells and plain names") {
  using namespace hstcad;
  CHECK(first_invalid_utf8("plain ÄÖü µm ∑ 😀") == std::string::npos);
  CHECK(first_invalid_utf8("a\xC0\xAF") == 1);
  CHECK(first_invalid_utf8("ab\xED\xA0\x80") == 2);
  CHECK(first_invalid_utf8("\xE0\x80\xAF") == 0);
  CHECK(first_invalid_utf8("\xF0\x80\x80\xAF") == 0);
  CHECK(first_invalid_utf8("\xF4\x90\x80\x80") == 0);
  CHECK(first_invalid_utf8("\xE2\x82") == 0);
  CHECK(first_invalid_utf8("\xED\x9F\xBF") == std::string::npos);  // U+D7FF, the last before the surrogates
  CHECK(printable("a\x1b[31mb\x07\n\tµ\xff") == "a\\x1B[31mb\\x07\n\tµ\\xFF");
  CHECK(printable("\xC2\x9B") == "\\u009B");  // C1 CSI
  CHECK(spreadsheet_safe("@SUM(1+1)") == "'@SUM(1+1)");
  CHECK(spreadsheet_safe("=1+1") == "'=1+1");
  CHECK(spreadsheet_safe("+cmd") == "'+cmd");
  CHECK(spreadsheet_safe("-2+3") == "'-2+3");
  CHECK(spreadsheet_safe("\tx") == "'\tx");
  CHECK(spreadsheet_safe("-1.5") == "-1.5");
  CHECK(spreadsheet_safe("+2e5") == "+2e5");
  CHECK(spreadsheet_safe("ex1") == "ex1");
  CHECK(why_not_plain_name("ex1-cylinder").empty());
  for (const char* bad : {"", ".", "..", ".hidden", "a/b", "index.csv", "index.pdf", "a\x1b", "caf\xE9"}) {
    INFO(bad);
    CHECK_FALSE(why_not_plain_name(bad).empty());
  }
}

TEST_CASE("one rule for control characters: C1 controls, bidi overrides and NUL in every text and name") {
  using namespace hstcad;
  // is_control: C0, DEL, C1 (U+009B is a CSI), the separators and the bidirectional controls.
  for (const char32_t cp : {U'\0', U'\x1b', U'\x7f', U'\u0085', U'\u009b', U'\u061c', U'\u200e', U'\u200f',
                            U'\u2028', U'\u202a', U'\u202e', U'\u2066', U'\u2069'})
    CHECK(is_control(cp));
  for (const char32_t cp : {U'a', U'µ', U'\u00a0', U'\u2013', U'\u2212', U'\u00e9'})
    CHECK_FALSE(is_control(cp));
  CHECK(first_control("Pump test \xE2\x80\xAE"
                      "exe.pdf") == std::optional<char32_t>(U'\u202e'));
  CHECK(first_control("a\tb") == std::optional<char32_t>(U'\t'));
  CHECK_FALSE(first_control("a\tb\nc", true));
  CHECK(first_control("caf\xE9") == std::optional<char32_t>(U'\ufffd'));  // not UTF-8
  // The terminal sees every one escaped, never raw.
  CHECK(printable("a\xE2\x80\xAE"
                  "b") == "a\\u202Eb");
  CHECK(printable("x\xC2\x9B"
                  "31m") == "x\\u009B31m");
  CHECK(printable(std::string("n\0l", 3)) == "n\\x00l");
  // A name with a C1 CSI or a bidi override is no plain name (it was, before issue 25).
  CHECK_THAT(why_not_plain_name("case\xC2\x9B"), Contains("control character U+009B"));
  CHECK_THAT(why_not_plain_name("Pump test \xE2\x80\xAE"
                                "fdp"),
             Contains("control character U+202E"));
}

TEST_CASE("a case title, a job or a template's title block with a bidi override or a C1 control is refused") {
  temp_dir t;
  const std::string text = read(example("ex1-cylinder.toml"));
  for (const auto& [from, to, field] :
       {std::tuple<std::string, std::string, std::string>{"job = \"", "job = \"\\u202E", "case.job"},
        {"title = \"", "title = \"Pump test \\u202Eexe.pdf ", "case.title"},
        {"title = \"", "title = \"\\u009B31m", "case.title"},
        {"title = \"", "title = \"a\\u0000b", "case.title"}}) {
    INFO(to);
    const auto c = t.path / "ex1-cylinder.toml";
    write(c, edit(text, from, to));
    const auto r = run("design " + q(c) + " --out " + q(t.path / "out"));
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Contains(field + ": "));
    CHECK_THAT(r.err, Contains("contains the control character U+"));
    CHECK_FALSE(fs::exists(t.path / "out"));
  }
  // The template's [title_block]: a checker of "\u202Edevorppa" would show "approved".
  write(t.path / "tpl.toml", "[title_block]\nchecker = \"\\u202Edevorppa\"\n");
  const auto r = run("dossier " + q(example("ex1-cylinder.toml")) + " --template " + q(t.path / "tpl.toml") +
                     " --out " + q(t.path / "out"));
  CHECK(r.code == 1);
  CHECK_THAT(r.err,
             Contains("title_block.checker: \"\\u202Edevorppa\": contains the control character U+202E"));
  CHECK_FALSE(fs::exists(t.path / "out"));
}

TEST_CASE("the smaller points of issue 25: a device as the template, an epoch past 9999, an empty --shard") {
  temp_dir t;
  // /dev/null as the template: an empty template, read at once (it waited 10 s for a FIFO's writer).
  const auto start = std::chrono::steady_clock::now();
  const auto r = run("design " + q(example("ex1-cylinder.toml")) + " --out " + q(t.path / "a"));
  REQUIRE(r.code == 0);
  const auto d = run("dossier " + q(example("ex1-cylinder.toml")) +
                     " --template /dev/null --png-dpi 30 --out " + q(t.path / "b"));
  INFO(d.output);
  CHECK(d.code == 0);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(9));
  // SOURCE_DATE_EPOCH beyond 9999-12-31 is refused; it printed "219250468-01-00".
  const auto undated = t.path / "undated.toml";
  write(undated, edit(read(example("ex1-cylinder.toml")), "date = \"2026-12-14\"\n", ""));
  const auto e = sh("SOURCE_DATE_EPOCH=9223372036854775807 " + std::string(HSTCAD_BINARY) + " dossier " +
                    q(undated) + " --png-dpi 30 --out " + q(t.path / "c"));
  CHECK(e.code == 1);
  CHECK_THAT(e.err,
             Contains("SOURCE_DATE_EPOCH: 9223372036854775807: expected a whole number of seconds since "
                      "1970, at most 253402300799 (9999-12-31)"));
  CHECK_FALSE(fs::exists(t.path / "c"));
  const auto ok = sh("SOURCE_DATE_EPOCH=253402300799 " + std::string(HSTCAD_BINARY) + " dossier " +
                     q(undated) + " --png-dpi 30 --out " + q(t.path / "c"));
  CHECK(ok.code == 0);
  CHECK_THAT(sh("pdftotext " + q(t.path / "c" / "undated" / "dossier.pdf") + " -").out,
             Contains("9999-12-31"));
  // --shard "" is refused, not a batch without shards that writes the index.
  const auto s = run("batch " + q(example("ex1-cylinder.toml")) + " --shard '' --out " + q(t.path / "s"));
  CHECK(s.code == 1);
  CHECK_THAT(s.err, Contains("--shard: \"\": expected K/N"));
  CHECK_FALSE(fs::exists(t.path / "s"));
}

TEST_CASE("init newdir/ is refused up front and creates nothing") {
  temp_dir t;
  const auto r = run("init hst " + q((t.path / "newdir").string() + "/"));
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Contains("is a directory; name the case file to write, e.g. "));
  CHECK_FALSE(fs::exists(t.path / "newdir"));
}
