// CsvWriter and OutputDir (include/swan/io/output.hpp).
#include <gtest/gtest.h>

#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <new>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/test_outputs.hpp"
#include "swan/io/output.hpp"

#include "support/allocation_counter.hpp"  // replaces operator new in this binary

using swan::testing::AllocationCount;

namespace swan {
namespace {

namespace fs = std::filesystem;

/// A fresh scratch directory per test, removed afterwards.
class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "swan_io_test_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    root_ = pattern;
  }
  void TearDown() override { swan::testing::RemoveUnlessKept(root_); }

  std::vector<std::string> Entries(const fs::path& dir) const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  static std::string Slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static void Spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

  fs::path root_;
};

// ---- CsvWriter -------------------------------------------------------------------------------

using CsvWriterTest = ScratchDir;

std::vector<std::string> SplitLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

TEST_F(CsvWriterTest, RowsReadBackWithStrtodEqualBitForBit) {
  const std::vector<std::string> header{"t", "x", "y", "z"};
  std::mt19937_64 rng(3);
  std::vector<std::vector<double>> rows;
  const std::vector<double> special{
      0.0, -0.0, 5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 0.1, 1.0 / 3.0, -123456789.125, 1e21, 1e-7};
  for (std::size_t k = 0; k + 3 < special.size(); k += 4) {
    rows.push_back({special[k], special[k + 1], special[k + 2], special[k + 3]});
  }
  for (int k = 0; k < 20000; ++k) {  // many rows: the buffer is flushed several times
    std::vector<double> r(4);
    for (double& v : r) v = std::bit_cast<double>(rng());
    for (double& v : r) {
      if (!std::isfinite(v)) v = 1.5;
    }
    rows.push_back(r);
  }
  const fs::path path = root_ / "telemetry.csv";
  {
    CsvWriter w(path, header);
    for (const auto& r : rows) w.WriteRow(r);
    EXPECT_EQ(w.rows(), rows.size());
    w.Close();
  }
  std::istringstream in(Slurp(path));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(SplitLine(line), header);
  std::size_t n = 0;
  while (std::getline(in, line)) {
    const auto cells = SplitLine(line);
    ASSERT_EQ(cells.size(), 4u) << line;
    ASSERT_LT(n, rows.size());
    for (std::size_t c = 0; c < 4; ++c) {
      const double back = std::strtod(cells[c].c_str(), nullptr);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(rows[n][c])) << cells[c];
    }
    ++n;
  }
  EXPECT_EQ(n, rows.size());
}

TEST_F(CsvWriterTest, WritingRowsDoesNotAllocate) {
  CsvWriter w(root_ / "t.csv", {"a", "b", "c", "d", "e", "f"});
  std::array<double, 6> row{0.1, -2.5e-300, 1.0 / 3.0, 123456.789, -0.0, 7.0};
  const long before = AllocationCount();
  for (int k = 0; k < 20000; ++k) {  // about 1.6 MB: many buffer flushes
    row[0] = k * 0.001;
    w.WriteRow(row);
  }
  const long after = AllocationCount();
  EXPECT_EQ(after - before, 0);
  // Control: the counter does see an allocation.
  std::vector<double> probe(1000, 1.0);
  volatile double sink = probe[999];
  (void)sink;
  EXPECT_GT(AllocationCount(), after);
  w.Close();
  EXPECT_EQ(w.rows(), 20000u);
}

TEST_F(CsvWriterTest, NonFiniteValuesAreRefusedAndNothingOfTheRowIsWritten) {
  const fs::path path = root_ / "t.csv";
  CsvWriter w(path, {"a", "b", "c"});
  const double good[3] = {1.0, 2.0, 3.0};
  w.WriteRow(good);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    const double row[3] = {0.5, bad, 0.25};
    try {
      w.WriteRow(row);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("column 'b' is not finite"), std::string::npos) << e.what();
    }
  }
  w.WriteRow(good);
  w.Close();
  EXPECT_EQ(Slurp(path), "a,b,c\n1,2,3\n1,2,3\n");
}

TEST_F(CsvWriterTest, DestructorFlushesWithoutClose) {
  const fs::path path = root_ / "t.csv";
  {
    CsvWriter w(path, {"a"});
    const double row[1] = {2.5};
    w.WriteRow(row);
  }
  EXPECT_EQ(Slurp(path), "a\n2.5\n");
}

TEST_F(CsvWriterTest, WrongRowWidthAndBadHeaderAreInvalidArguments) {
  CsvWriter w(root_ / "t.csv", {"a", "b"});
  const double row[3] = {1, 2, 3};
  EXPECT_THROW(w.WriteRow(row), std::invalid_argument);
  EXPECT_THROW(CsvWriter(root_ / "u.csv", {"a,b"}), std::invalid_argument);
  EXPECT_THROW(CsvWriter(root_ / "u.csv", {}), std::invalid_argument);
}

TEST_F(CsvWriterTest, DiskFullIsAnIoError) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "/dev/full not available";
  try {
    CsvWriter w("/dev/full", {"a"});
    const double row[1] = {1.0};
    w.WriteRow(row);
    w.Close();
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}

TEST_F(CsvWriterTest, FailedWriterRefusesFurtherRows) {
  // The rows fit in the buffer; the failure shows when it is flushed, then the writer is closed.
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "/dev/full not available";
  auto w = std::make_unique<CsvWriter>("/dev/full", std::vector<std::string>{"a"});
  const double row[1] = {1.0};
  w->WriteRow(row);
  EXPECT_THROW(w->Close(), IoError);
  EXPECT_THROW(w->WriteRow(row), IoError);
}

TEST_F(CsvWriterTest, UncreatableFileIsAnIoError) {
  Spit(root_ / "afile", "x");
  EXPECT_THROW(CsvWriter(root_ / "afile" / "t.csv", {"a"}), IoError);
}

// ---- OutputDir -------------------------------------------------------------------------------

using OutputDirTest = ScratchDir;

TEST_F(OutputDirTest, FilesAppearOnlyAtCommit) {
  const fs::path dir = root_ / "out";
  {
    OutputDir out(dir);
    EXPECT_EQ(out.temp_path().parent_path(), root_);
    EXPECT_EQ(out.temp_path().filename().string().rfind(".swan-tmp-", 0), 0u);
    Spit(out.PathOf("summary.json"), "{}");
    EXPECT_FALSE(fs::exists(dir));
    out.Commit();
    EXPECT_TRUE(out.committed());
  }
  EXPECT_EQ(Slurp(dir / "summary.json"), "{}");
  EXPECT_TRUE(fs::exists(dir / std::string(OutputDir::kMarkerFile)));
  EXPECT_EQ(Entries(root_), std::vector<std::string>{"out"});
}

TEST_F(OutputDirTest, AbandonedRunLeavesNothing) {
  const fs::path dir = root_ / "out";
  try {
    OutputDir out(dir);
    Spit(out.PathOf("telemetry.csv"), "t\n0\n");
    throw std::runtime_error("mission failed to start");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(Entries(root_).empty());
}

TEST_F(OutputDirTest, EarlierOutputIsReplacedWhole) {
  const fs::path dir = root_ / "out";
  {
    OutputDir out(dir);
    Spit(out.PathOf("old.csv"), "old");
    out.Commit();
  }
  {
    OutputDir out(dir / "");  // trailing slash names the same directory
    Spit(out.PathOf("new.csv"), "new");
    EXPECT_EQ(Slurp(dir / "old.csv"), "old");  // untouched until commit
    out.Commit();
  }
  EXPECT_EQ(Entries(dir), (std::vector<std::string>{std::string(OutputDir::kMarkerFile), "new.csv"}));
  EXPECT_EQ(Entries(root_), std::vector<std::string>{"out"});
}

TEST_F(OutputDirTest, EmptyExistingDirectoryIsReplaced) {
  const fs::path dir = root_ / "out";
  fs::create_directory(dir);
  OutputDir out(dir);
  Spit(out.PathOf("a"), "a");
  out.Commit();
  EXPECT_EQ(Slurp(dir / "a"), "a");
}

TEST_F(OutputDirTest, FileInTheWayIsRefusedAndKept) {
  const fs::path dir = root_ / "out";
  Spit(dir, "precious");
  try {
    OutputDir out(dir);
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a directory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Slurp(dir), "precious");
  EXPECT_EQ(Entries(root_), std::vector<std::string>{"out"});
}

TEST_F(OutputDirTest, ForeignDirectoryIsRefusedAndKept) {
  const fs::path dir = root_ / "home";
  fs::create_directory(dir);
  Spit(dir / "thesis.tex", "years of work");
  EXPECT_THROW(OutputDir{dir}, IoError);
  EXPECT_EQ(Slurp(dir / "thesis.tex"), "years of work");
  EXPECT_EQ(Entries(root_), std::vector<std::string>{"home"});
}

TEST_F(OutputDirTest, ParentThatIsAFileIsAnIoError) {
  Spit(root_ / "afile", "x");
  try {
    OutputDir out(root_ / "afile" / "out");
    ADD_FAILURE() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("afile"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Entries(root_), std::vector<std::string>{"afile"});
}

TEST_F(OutputDirTest, MissingParentsAreCreated) {
  const fs::path dir = root_ / "a" / "b" / "out";
  OutputDir out(dir);
  out.Commit();
  EXPECT_TRUE(fs::is_directory(dir));
}

TEST_F(OutputDirTest, CsvWriterInsideOutputDirCommitsTogether) {
  const fs::path dir = root_ / "run";
  OutputDir out(dir);
  {
    CsvWriter w(out.PathOf("telemetry.csv"), {"t", "x"});
    const double row[2] = {0.0, 1.25};
    w.WriteRow(row);
    w.Close();
  }
  out.Commit();
  EXPECT_EQ(Slurp(dir / "telemetry.csv"), "t,x\n0,1.25\n");
}

// ---- reliability round 2 (issue 18): debris, races, parents, names, modes -------------------

TEST_F(OutputDirTest, ALegalNameOfTwoHundredFiftyFiveCharactersWorks) {
  const fs::path dir = root_ / std::string(255, 'n');
  OutputDir out(dir);
  EXPECT_LT(out.temp_path().filename().string().size(), 20u);
  Spit(out.PathOf("a"), "a");
  out.Commit();
  EXPECT_EQ(Slurp(dir / "a"), "a");
}

TEST_F(OutputDirTest, DirectoriesFollowTheUmaskLikeTheFiles) {
  const mode_t old = ::umask(022);
  {
    OutputDir out(root_ / "p" / "out");
    Spit(out.PathOf("a"), "a");
    out.Commit();
  }
  ::umask(old);
  auto mode = [](const fs::path& p) { return fs::status(p).permissions() & fs::perms::mask; };
  const fs::perms dir_mode = fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                             fs::perms::others_read | fs::perms::others_exec;  // 0755
  EXPECT_EQ(mode(root_ / "p"), dir_mode);
  EXPECT_EQ(mode(root_ / "p" / "out"), dir_mode);
  EXPECT_EQ(mode(root_ / "p" / "out" / "a"),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);  // 0644
}

TEST_F(OutputDirTest, MissingParentsItCreatedAreRemovedWhenTheRunIsAbandoned) {
  fs::create_directory(root_ / "kept");
  {
    OutputDir out(root_ / "kept" / "a" / "b" / "out");
    Spit(out.PathOf("telemetry.csv"), "t\n0\n");
  }  // no Commit: as after a full disk
  EXPECT_EQ(Entries(root_), std::vector<std::string>{"kept"});
  EXPECT_TRUE(Entries(root_ / "kept").empty());
}

TEST_F(OutputDirTest, AParentThatSomethingElseFilledMeanwhileStays) {
  {
    OutputDir out(root_ / "a" / "out");
    Spit(root_ / "a" / "note.txt", "someone else's");
  }
  EXPECT_EQ(Slurp(root_ / "a" / "note.txt"), "someone else's");
  EXPECT_EQ(Entries(root_ / "a"), std::vector<std::string>{"note.txt"});
}

TEST_F(OutputDirTest, ATemporaryLeftByAKilledProcessIsRemovedByTheNextRun) {
  const fs::path dir = root_ / "out";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Dies without unwinding, as under SIGKILL: the temporary directory stays, its lock goes.
    auto* out = new OutputDir(dir);
    Spit(out->PathOf("telemetry.csv"), "t\n0\n");
    std::_Exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_EQ(Entries(root_).size(), 1u);
  EXPECT_EQ(Entries(root_)[0].rfind(std::string(OutputDir::kTempPrefix), 0), 0u);
  {
    OutputDir out(dir);
    EXPECT_EQ(Entries(root_), std::vector<std::string>{out.temp_path().filename().string()});
    out.Commit();
  }
  EXPECT_EQ(Entries(root_), std::vector<std::string>{"out"});
}

TEST_F(OutputDirTest, ALiveRunsTemporaryAndAForeignLookalikeAreNeverRemoved) {
  OutputDir live(root_ / "first");
  Spit(live.PathOf("telemetry.csv"), "t\n");
  fs::create_directory(root_ / (std::string(OutputDir::kTempPrefix) + "mine"));  // no marker: not SWAN's
  Spit(root_ / (std::string(OutputDir::kTempPrefix) + "mine") / "data", "x");
  {
    OutputDir second(root_ / "second");
    second.Commit();
  }
  EXPECT_EQ(Slurp(live.PathOf("telemetry.csv")), "t\n");
  EXPECT_EQ(Slurp(root_ / (std::string(OutputDir::kTempPrefix) + "mine") / "data"), "x");
  live.Commit();
  EXPECT_TRUE(fs::exists(root_ / "first" / "telemetry.csv"));
}

TEST_F(OutputDirTest, ManyConcurrentPairsIntoOneNewDirectoryBothSucceedAndOneWinsWhole) {
  constexpr int kPairs = 200;
  int failures = 0;
  for (int i = 0; i < kPairs; ++i) {
    const fs::path dir = root_ / ("out" + std::to_string(i));
    std::atomic<int> ready{0};
    std::array<std::string, 2> errors;
    auto run = [&](int who) {
      try {
        OutputDir out(dir);
        Spit(out.PathOf("who"), std::to_string(who));
        Spit(out.PathOf("check"), std::to_string(who));
        ready.fetch_add(1);
        while (ready.load() < 2) {
        }
        out.Commit();
      } catch (const std::exception& e) {
        errors[static_cast<std::size_t>(who)] = e.what();
      }
    };
    std::thread a(run, 0), b(run, 1);
    a.join();
    b.join();
    for (const std::string& e : errors) {
      if (!e.empty()) {
        ++failures;
        ADD_FAILURE() << "pair " << i << ": " << e;
      }
    }
    const std::string who = Slurp(dir / "who");
    EXPECT_TRUE(who == "0" || who == "1") << who;
    EXPECT_EQ(Slurp(dir / "check"), who);  // whole: both files from the same run
    ASSERT_EQ(Entries(root_).size(), static_cast<std::size_t>(i + 1)) << "debris after pair " << i;
    if (failures > 3) break;
  }
}

}  // namespace
}  // namespace swan
