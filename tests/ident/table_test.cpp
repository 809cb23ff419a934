// The recordings' reader: every malformed field is reported with its file, line, column and
// value; uniform sampling is checked against --fs or the record's own span; write/read round
// trips exactly.
#include <gtest/gtest.h>

#include "../expect_invalid.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "mla/ident/table.hpp"

namespace {

namespace id = mla::ident;

void expect_error(const std::string& text, const std::string& expected) {
  mla::test::expect_invalid_argument([&] { (void)id::parse_table(text, "rec.csv", "t"); },
                                     expected);
}

TEST(Table, ParsesHeaderRowsCommentsAndLines) {
  const id::Table t = id::parse_table(
      "# a recording\nt,u, y\r\n0,1,2\n\n0.5, -1.5e-3 ,3\n# end\n1,0,4\n", "rec.csv", "t");
  ASSERT_EQ(t.rows(), 3u);
  EXPECT_EQ(t.names, (std::vector<std::string>{"t", "u", "y"}));
  EXPECT_EQ(t.lines, (std::vector<std::size_t>{3, 5, 7}));
  EXPECT_DOUBLE_EQ(t.column("u")[1], -1.5e-3);
  EXPECT_DOUBLE_EQ(t.column("y")[2], 4.0);
  EXPECT_TRUE(t.has("y"));
  EXPECT_FALSE(t.has("q"));
}

TEST(Table, NamesFileLineColumnAndValueOfEveryBadField) {
  expect_error("t,u\n0,1\n0.1,nan\n", "rec.csv:3: column 2 (u): 'nan' is not a finite");
  expect_error("t,u\n0,1\n0.1,inf\n", "rec.csv:3: column 2 (u): 'inf'");
  expect_error("t,u\n0,1\n0.1,0x10\n", "'0x10' is not a finite decimal number");
  expect_error("t,u\n0,1\n0.1,1.5abc\n", "'1.5abc'");
  expect_error("t,u\n0,1\n0.1,\n", "rec.csv:3: column 2 (u): missing sample");
  expect_error("t,u\n0,1\n0.1\n", "rec.csv:3: 1 fields, the header has 2");
  expect_error("t,u\n0,1\n0.1,2,3\n", "rec.csv:3: 3 fields");
  expect_error("t,u,u\n0,1,2\n", "rec.csv:1: column 3: duplicate column name 'u'");
  expect_error("time,u\n0,1\n", "rec.csv: no column 't' (columns: time, u)");
  expect_error("t,u\n0,1\n0.2,1\n0.2,3\n", "rec.csv:4: column 1 (t): 0.2 does not increase "
                                           "(previous 0.2 at line 3)");
  expect_error("t,u\n0,1\n-1,1\n", "column 1 (t): -1 does not increase");
  expect_error("t,,u\n0,1,2\n", "column 2 of the header has no name");
  expect_error("", "no header line");
  expect_error("t,u\n0,1\n", "1 rows, at least 2 needed");
  expect_error("t,u\n0,1\n1,\x01\x02\n", "'\\x01\\x02'");
}

TEST(Table, MissingColumnNamesTheColumnsPresent) {
  const id::Table t = id::parse_table("t,force,velocity\n0,1,2\n1,2,3\n", "rec.csv", "t");
  try {
    (void)t.column("speed");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "rec.csv: no column 'speed' (columns: t, force, velocity)");
  }
}

TEST(Table, UniformSamplingAgainstFsOrTheSpan) {
  const id::Table ok = id::parse_table("t,u\n0,0\n0.01,1\n0.02,0\n0.030004,1\n", "a.csv", "t");
  EXPECT_DOUBLE_EQ(id::check_uniform_sampling(ok, 100.0), 100.0);
  EXPECT_NEAR(id::check_uniform_sampling(ok), 1.0 / 0.010001333, 1e-3);
  try {
    (void)id::check_uniform_sampling(ok, 50.0);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("a.csv:3: t = 0.01 s is off the uniform grid t0 + k / fs = 0.02 s (fs = 50 "
                     "Hz, from --fs"), std::string::npos) << m;
  }
  const id::Table gap = id::parse_table("t,u\n0,0\n0.01,1\n0.02,0\n0.05,1\n0.06,1\n", "g.csv", "t");
  try {
    (void)id::check_uniform_sampling(gap, 100.0);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("g.csv:5: t = 0.05 s"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)id::check_uniform_sampling(ok, -1.0), std::invalid_argument);
}

TEST(Table, WriteReadRoundTripIsExact) {
  const std::vector<double> t = {0.0, 0.1, 0.30000000000000004}, v = {1.0 / 3.0, -2e-300, 7e22};
  const auto path = std::filesystem::temp_directory_path() / "ident_table_round_trip.csv";
  id::write_table(path, {"t", "v"}, {&t, &v});
  const id::Table back = id::read_recording(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.column("t"), t);
  EXPECT_EQ(back.column("v"), v);
  EXPECT_THROW((void)id::read_recording(path), std::invalid_argument);  // gone: named error
}

}  // namespace
