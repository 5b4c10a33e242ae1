// Shard records are untrusted input (issue 25): anyone who may write OUT can plant or edit the
// records `hstcad index` reads. Each forged record here (sizes, counts, non-finite and
// out-of-range options, foreign folders, other catalogues, a link planted for the records folder)
// gets exit 1, a message naming the record, the field and the rule, and no write outside OUT.
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "support.hpp"

using namespace hstcad::test;
using nlohmann::json;

namespace {

/// Every file under `root` with its bytes (for "nothing written").
std::map<std::string, std::string> tree(const fs::path& root) {
  std::map<std::string, std::string> out;
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && !e.is_symlink()) out[fs::relative(e.path(), root).string()] = read(e.path());
  return out;
}

/// One shard of a batch of ex1-cylinder and one of the ex1 exploration, run once: the records
/// every case below forges a copy of.
struct records {
  temp_dir t;
  fs::path pristine;  // OUT after the two shards
  records() {
    pristine = t.path / "pristine";
    const auto cases = t.path / "cases";
    fs::create_directories(cases);
    fs::copy_file(example("ex1-cylinder.toml"), cases / "ex1-cylinder.toml");
    REQUIRE(run("batch " + q(cases) + " --png-dpi 30 --out " + q(pristine) + " --shard 0/1").code == 0);
    REQUIRE(run("explore " + q(example("ex1-explore.toml")) + " --png-dpi 30 --out " + q(pristine) +
                " --shard 0/1")
                .code == 0);
    REQUIRE(fs::exists(pristine / ".hstcad-shards" / "batch.0-of-1.json"));
    REQUIRE(fs::exists(pristine / ".hstcad-shards" / "ex1-explore-explore.0-of-1.json"));
  }
};

const std::string batch_record = "batch.0-of-1.json", explore_record = "ex1-explore-explore.0-of-1.json";

/// A copy of the pristine OUT with `record` edited by `edit`; `hstcad index` on it must exit 1
/// naming the record and `expect`, and leave the copy as it was (no index, no exploration, the
/// records kept) and `outside` untouched.
void refused(const records& r, const std::string& record, const std::function<void(json&)>& edit,
             const std::vector<std::string>& expect) {
  temp_dir t;
  const auto out = t.path / "out";
  fs::copy(r.pristine, out, fs::copy_options::recursive);
  const auto file = out / ".hstcad-shards" / record;
  json j = json::parse(read(file));
  edit(j);
  std::ofstream(file, std::ios::trunc) << j.dump();
  const auto before = tree(out);
  const auto res = run("index " + q(out));
  INFO(res.output);
  CHECK(res.code == 1);
  // The record by name, or (for a check of a whole run's records) the run's records as a pattern.
  CHECK_THAT(res.err, Catch::Matchers::Contains(".hstcad-shards/" + record.substr(0, record.find(".0-of-"))));
  for (const auto& e : expect) CHECK_THAT(res.err, Catch::Matchers::Contains(e));
  CHECK(tree(out) == before);
}

}  // namespace

TEST_CASE("forged counts, codes and names in a batch record are refused, naming the field and the rule") {
  const records r;
  const auto set = [](const char* key, json v) { return [key, v](json& j) { j[key] = v; }; };
  refused(r, batch_record, set("shards", 4294967295u), {"shards: 4294967295: must lie in [1, 10000]"});
  refused(r, batch_record, set("shard", 1), {"shard: 1: must lie in [0, 0]"});
  refused(r, batch_record, set("cases", 1e11), {"cases: 100000000000.0: must be a whole number"});
  refused(r, batch_record, set("cases", 20000000), {"cases: 20000000: must lie in [1, 1000000]"});
  refused(r, batch_record, set("cases", "1"), {"cases: \"1\": must be a whole number"});
  refused(r, batch_record, set("tool", "hstcad 0.0.1"),
          {"tool: hstcad 0.0.1: the record is of another hstcad"});
  refused(r, batch_record, set("cases_sha256", "abc"), {"cases_sha256: abc: must be 64 lowercase"});
  const auto entry = [](const char* key, json v) { return [key, v](json& j) { j["entries"][0][key] = v; }; };
  refused(r, batch_record, entry("code", 256), {"entries[0].code: 256: must lie in [0, 4]"});
  refused(r, batch_record, entry("code", 1), {"entries[0].code: 1: a failed case has the exit code"});
  refused(r, batch_record, entry("status", "approved"), {"entries[0].status: approved: must be written"});
  refused(r, batch_record, entry("position", 5), {"entries[0].position: 5: must lie in [0, 0]"});
  refused(r, batch_record, entry("name", "../ex1-cylinder"), {"entries[0].name: ../ex1-cylinder: the name"});
  refused(r, batch_record, entry("name", "hst-design1"),
          {"entries[0].name: hst-design1: must be the stem of its case_path"});
  refused(r, batch_record, [](json& j) { j["entries"].push_back(j["entries"][0]); },
          {"entries: 2 entries: a record has at most its batch's 1 cases"});
  refused(r, batch_record, [](json& j) { j.erase("entries"); }, {"entries", "missing"});
}

TEST_CASE("forged options in an exploration record are refused: dpi, dossiers, folder, catalogues") {
  const records r;
  const auto opt = [](const char* key, json v) { return [key, v](json& j) { j["options"][key] = v; }; };
  // The shard writes the dpi as the number's shortest text ("30"); a forged one is read the same way.
  refused(r, explore_record, opt("png_dpi", "nan"), {"options.png_dpi: \"nan\": must lie in [30, 600]"});
  refused(r, explore_record, opt("png_dpi", "0"), {"options.png_dpi: \"0\": must lie in [30, 600]"});
  refused(r, explore_record, opt("png_dpi", "1e5"), {"options.png_dpi: \"1e5\": must lie in [30, 600]"});
  refused(r, explore_record, opt("png_dpi", "1500"), {"options.png_dpi: \"1500\": must lie in [30, 600]"});
  refused(r, explore_record, opt("png_dpi", 30),
          {"options.png_dpi", "must be null or a number written as text"});
  refused(r, explore_record, opt("dossiers", 50), {"options.dossiers: 50: must lie in [0, 20]"});
  refused(r, explore_record, [](json& j) { j["alternatives_count"] = 1e5; },
          {"alternatives_count: 100000.0: must be a whole number"});
  // Another case's folder: the batch's ex1-cylinder, whose dossier the index would replace.
  refused(r, explore_record, [](json& j) { j["folder"] = "ex1-cylinder"; },
          {"folder: ex1-cylinder: must be the case's own exploration folder, \"ex1-explore-explore\""});
  // The catalogues of whoever runs index, named by a forged record: other bytes than the shard read.
  temp_dir own;
  fs::copy(HSTCAD_CATALOGUES, own.path / "catalogues", fs::copy_options::recursive);
  std::ofstream(own.path / "catalogues" / "pumps.csv", std::ios::app) << "\n";
  refused(r, explore_record, opt("catalogues", (own.path / "catalogues").string()),
          {"options.inputs_sha256", "are not what the shards read"});
}

TEST_CASE("a record too large or not a file, and a records folder planted as a link, are refused") {
  const records r;
  {
    // A 65 MiB sparse record: refused by its size, not read.
    temp_dir t;
    const auto out = t.path / "out";
    fs::copy(r.pristine, out, fs::copy_options::recursive);
    fs::resize_file(out / ".hstcad-shards" / batch_record, (std::uintmax_t{65} << 20));
    const auto res = run("index " + q(out));
    CHECK(res.code == 1);
    CHECK_THAT(res.err, Catch::Matchers::Contains("68157440 bytes: a record has at most 64 MiB"));
    CHECK_FALSE(fs::exists(out / "index.csv"));
  }
  {
    // A FIFO named as a record: refused at once, never opened for a blocking read.
    temp_dir t;
    const auto out = t.path / "out";
    fs::copy(r.pristine, out, fs::copy_options::recursive);
    REQUIRE(::mkfifo((out / ".hstcad-shards" / "x.json").c_str(), 0600) == 0);
    const auto res = run("index " + q(out));
    CHECK(res.code == 1);
    CHECK_THAT(res.err, Catch::Matchers::Contains("x.json: the record is not a regular file"));
  }
  {
    // The records folder a link to a folder outside OUT: index refuses it and removes nothing there.
    temp_dir t;
    const auto out = t.path / "out", elsewhere = t.path / "elsewhere";
    fs::copy(r.pristine, out, fs::copy_options::recursive);
    fs::rename(out / ".hstcad-shards", elsewhere);
    fs::create_directory_symlink(elsewhere, out / ".hstcad-shards");
    const auto before = tree(elsewhere);
    const auto res = run("index " + q(out));
    INFO(res.output);
    CHECK(res.code == 1);
    CHECK_THAT(res.err, Catch::Matchers::Contains("the records folder is a symbolic link"));
    CHECK(tree(elsewhere) == before);
    CHECK_FALSE(fs::exists(out / "index.csv"));
    // A record that is itself a link is refused too.
    fs::remove(out / ".hstcad-shards");
    fs::create_directory(out / ".hstcad-shards");
    fs::create_symlink(elsewhere / batch_record, out / ".hstcad-shards" / batch_record);
    const auto res2 = run("index " + q(out));
    CHECK(res2.code == 1);
    CHECK_THAT(res2.err, Catch::Matchers::Contains("the record is a symbolic link"));
    CHECK(tree(elsewhere) == before);
  }
  {
    // A shard does not write its record through a planted link either (exit 3), and nothing
    // appears where the link points.
    temp_dir t;
    const auto out = t.path / "out", elsewhere = t.path / "elsewhere";
    fs::create_directories(out);
    fs::create_directories(elsewhere);
    fs::create_directory_symlink(elsewhere, out / ".hstcad-shards");
    const auto res =
        run("explore " + q(example("ex1-explore.toml")) + " --png-dpi 30 --out " + q(out) + " --shard 0/2");
    INFO(res.output);
    CHECK(res.code == 3);
    CHECK_THAT(res.err, Catch::Matchers::Contains("it is a symbolic link"));
    CHECK(fs::is_empty(elsewhere));
  }
}

TEST_CASE("the untouched records still index: the forging cases above refuse only what was forged") {
  const records r;
  temp_dir t;
  const auto out = t.path / "out";
  fs::copy(r.pristine, out, fs::copy_options::recursive);
  const auto res = run("index " + q(out));
  INFO(res.output);
  CHECK(res.code == 0);
  CHECK(fs::exists(out / "index.csv"));
  CHECK(fs::exists(out / "ex1-explore-explore" / "alternatives.csv"));
  CHECK_FALSE(fs::exists(out / ".hstcad-shards"));
}
