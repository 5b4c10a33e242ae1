// batch --shard K/N, explore --shard K/N and hstcad index, without a scheduler: the shards run one
// after another, and their outputs after the index step are compared with one run without
// --shard, file by file and byte by byte. scripts/slurm-batch runs the same on a real Slurm
// (slurm_test.sh).
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "support.hpp"

using namespace hstcad::test;

namespace {

/// Every regular file under `root`, relative to it.
std::set<std::string> files_under(const fs::path& root) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), root).string());
  return out;
}

/// The two trees hold the same files with the same bytes.
void check_same_tree(const fs::path& a, const fs::path& b) {
  const auto fa = files_under(a), fb = files_under(b);
  REQUIRE(fa == fb);
  for (const auto& f : fa) {
    INFO(f);
    CHECK(read(a / f) == read(b / f));
  }
}

const std::string opts = " --png-dpi 30";

}  // namespace

TEST_CASE("a bad shard K/N is refused naming --shard, the value and the rule, exit 1") {
  temp_dir t;
  for (const char* bad : {"4/4", "0/0", "x", "1/", "-1/4", "0/20000", "1/2/3", ""}) {
    INFO(bad);
    const auto b =
        run("batch " + q(example("ex1-cylinder.toml")) + " --out " + q(t.path / "o") + " --shard " + q(bad));
    CHECK(b.code == 1);
    CHECK_THAT(b.err, Catch::Matchers::StartsWith(std::string("command line: --shard: \"") + bad + "\": "));
    const auto e =
        run("explore " + q(example("ex1-explore.toml")) + " --out " + q(t.path / "o") + " --shard " + q(bad));
    CHECK(e.code == 1);
    CHECK_THAT(e.err, Catch::Matchers::StartsWith(std::string("command line: --shard: \"") + bad + "\": "));
  }
  CHECK_THAT(run("batch x.toml --shard 4/4").err, Catch::Matchers::Contains("K must be less than N"));
  CHECK_THAT(run("batch x.toml --shard 0/0").err, Catch::Matchers::Contains("N must be in [1, 10000]"));
  CHECK_FALSE(fs::exists(t.path / "o"));
}

TEST_CASE("3 batch shards and the index give the same bytes as one batch, a failing case included") {
  temp_dir t;
  const auto cases = t.path / "cases";
  fs::create_directories(cases);
  for (const char* ex : {"ex1-cylinder.toml", "hst-design1.toml", "hst-design2.toml"})
    fs::copy_file(fs::path(HSTCAD_EXAMPLES) / ex, cases / ex);
  std::ofstream(cases / "broken.toml") << "[case]\ncircuit = \"closd\"\n";
  const std::string batch = "batch " + q(cases) + opts + " -j 2 --out ";
  const auto one = run(batch + q(t.path / "one"));
  REQUIRE(one.code == 1);  // the broken case

  std::set<std::string> seen;
  for (int k = 0; k < 3; ++k) {
    const auto s = run(batch + q(t.path / "sharded") + " --shard " + std::to_string(k) + "/3");
    INFO(s.output);
    // Sorted names: broken, ex1-cylinder, hst-design1, hst-design2: shard 0 has the first and the last.
    const std::vector<std::vector<std::string>> mine = {
        {"broken", "hst-design2"}, {"ex1-cylinder"}, {"hst-design1"}};
    for (const auto& c : mine[k]) {
      CHECK_THAT(s.out, Catch::Matchers::Contains(c + ": "));
      seen.insert(c);
    }
    CHECK(s.code == (k == 0 ? 1 : 0));
    CHECK_FALSE(fs::exists(t.path / "sharded" / "index.csv"));  // a shard writes no index
    CHECK(fs::exists(t.path / "sharded" / ".hstcad-shards" / ("batch." + std::to_string(k) + "-of-3.json")));
  }
  CHECK(seen.size() == 4);
  // Shards 0 and 1 only: the index names the missing one and writes nothing.
  fs::copy(t.path / "sharded", t.path / "partial", fs::copy_options::recursive);
  fs::remove(t.path / "partial" / ".hstcad-shards" / "batch.2-of-3.json");
  const auto partial = run("index " + q(t.path / "partial"));
  CHECK(partial.code == 1);
  CHECK_THAT(partial.err, Catch::Matchers::Contains("batch: no record of shard 2/3 (of 3 shards)"));
  CHECK_FALSE(fs::exists(t.path / "partial" / "index.csv"));

  const auto index = run("index " + q(t.path / "sharded"));
  INFO(index.output);
  CHECK(index.code == 1);  // the worst case's exit code, as the batch's
  CHECK_THAT(index.out, Catch::Matchers::Contains("4 cases, 1 failed; index:"));
  check_same_tree(t.path / "one", t.path / "sharded");  // the records are gone too

  // Without records: the case folders as they are, each unchanged.
  const auto again = run("index " + q(t.path / "sharded"));
  CHECK(again.code == 0);
  const std::string csv = read(t.path / "sharded" / "index.csv");
  CHECK_THAT(csv, Catch::Matchers::Contains("\nhst-design2,unchanged,closed,MA-22.7,"));
  CHECK_THAT(csv, !Catch::Matchers::Contains("broken"));
}

TEST_CASE("explore shards and the index give the same bytes as one exploration") {
  temp_dir t;
  const std::string explore = "explore " + q(example("ex1-explore.toml")) + opts + " --dossiers 1 --out ";
  REQUIRE(run(explore + q(t.path / "one")).code == 0);
  for (int k = 0; k < 4; ++k) {
    const auto s = run(explore + q(t.path / "sharded") + " -j 1 --shard " + std::to_string(k) + "/4");
    INFO(s.output);
    REQUIRE(s.code == 0);
    // 15 alternatives: shard k has a(k+1), a(k+5), a(k+9) and, for k < 3, a(k+13).
    CHECK_THAT(s.out, Catch::Matchers::StartsWith(
                          fmt::format("shard {}/4: {} of 15 alternatives", k, k < 3 ? 4 : 3)));
  }
  CHECK_FALSE(fs::exists(t.path / "sharded" / "ex1-explore-explore"));  // nothing but the records

  // Records of two runs (4 shards and 2) are refused, naming the record.
  fs::copy(t.path / "sharded", t.path / "mixed", fs::copy_options::recursive);
  REQUIRE(run(explore + q(t.path / "mixed") + " --shard 1/2").code == 0);
  const auto mixed = run("index " + q(t.path / "mixed"));
  CHECK(mixed.code == 1);
  CHECK_THAT(mixed.err, Catch::Matchers::Contains("this record is of another run"));

  const auto index = run("index " + q(t.path / "sharded") + " -j 2");
  INFO(index.output);
  REQUIRE(index.code == 0);
  CHECK_THAT(index.out, Catch::Matchers::Contains("ex1-explore-explore/ from its shards"));
  check_same_tree(t.path / "one", t.path / "sharded");
}
