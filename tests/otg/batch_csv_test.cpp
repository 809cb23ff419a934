// The `mla otg batch` CSV reader: well-formed input, and every kind of malformed line refused
// with its line number, field and (printable) value.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "mla/otg/batch_csv.hpp"

namespace mla::otg {
namespace {

std::string error_of(const std::string& text) {
  try {
    (void)parse_batch_csv(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

const std::string kHeader = std::string(kBatchHeader) + "\n";

TEST(BatchCsv, ReadsProblemsWithLineNumbers) {
  const auto problems = parse_batch_csv(
      " case , p0,v0,a0,target,vmax,amax,dmax,jmax\r\n"
      "fig43,0,0.4,0,0.1,1,16,16,250\r\n"
      "\n"
      "  \t\n"
      "back , 2 ,-0.5,3e-1,-1,1,2,2.5,1E1\n"
      "last,-0,+1,0,1,1,1,1,1");  // no final newline
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].case_id, "fig43");
  EXPECT_EQ(problems[0].line, 2);
  EXPECT_EQ(problems[0].start.v, 0.4);
  EXPECT_EQ(problems[0].limits.j_max, 250.0);
  EXPECT_EQ(problems[1].case_id, "back");
  EXPECT_EQ(problems[1].line, 5);
  EXPECT_EQ(problems[1].start.p, 2.0);
  EXPECT_EQ(problems[1].start.a, 0.3);
  EXPECT_EQ(problems[1].target, -1.0);
  EXPECT_EQ(problems[1].limits.d_max, 2.5);
  EXPECT_EQ(problems[1].limits.j_max, 10.0);
  EXPECT_EQ(problems[2].line, 6);
  EXPECT_EQ(problems[2].start.v, 1.0);
  EXPECT_TRUE(parse_batch_csv(kHeader).empty());
}

TEST(BatchCsv, RefusesMalformedLinesNamingLineFieldAndValue) {
  EXPECT_EQ(error_of(kHeader + "a,0,0,0x10,1,1,1,1,1\n"),
            "line 2: a0 = '0x10' is not a decimal number");
  EXPECT_EQ(error_of(kHeader + "a,0,0,0,1,1,1,1,1\nb,0,0,0,1,inf,1,1,1\n"),
            "line 3: vmax = 'inf' is not a decimal number");
  EXPECT_EQ(error_of(kHeader + "a,0,0,nan,1,1,1,1,1\n"),
            "line 2: a0 = 'nan' is not a decimal number");
  EXPECT_EQ(error_of(kHeader + "a,0,0,0,1,1,1,1,1x\n"),
            "line 2: jmax = '1x' is not a decimal number");
  EXPECT_EQ(error_of(kHeader + "a,0,0,0,,1,1,1,1\n"),
            "line 2: target = '' is not a decimal number");
  EXPECT_EQ(error_of(kHeader + "a,1 2,0,0,1,1,1,1,1\n"),
            "line 2: p0 = '1 2' is not a decimal number");
  EXPECT_EQ(error_of(kHeader + "short,0,0\n"),
            "line 2: expected 9 fields (case,p0,v0,a0,target,vmax,amax,dmax,jmax), got 3");
  EXPECT_EQ(error_of(kHeader + "long,0,0,0,1,1,1,1,1,\n"),
            "line 2: expected 9 fields (case,p0,v0,a0,target,vmax,amax,dmax,jmax), got 10");
  EXPECT_EQ(error_of(kHeader + ",0,0,0,1,1,1,1,1\n"), "line 2: case is empty");
  // Binary garbage is never echoed raw.
  EXPECT_EQ(error_of(kHeader + std::string("a\x01\xff,0,0,0,1,1,1,1,1\n")),
            "line 2: case = 'a\\x01\\xFF' must be printable ASCII");
  EXPECT_EQ(error_of(kHeader + std::string("a,0,0,\x1b[31m,1,1,1,1,1\n")),
            "line 2: a0 = '\\x1B[31m' is not a decimal number");
  EXPECT_EQ(error_of(kHeader + std::string("a,0,0,0,1,1,1,1,1\0", 18) + "\n"),
            "line 2: jmax = '1\\x00' is not a decimal number");
}

TEST(BatchCsv, RefusesAMissingOrWrongHeader) {
  EXPECT_EQ(error_of(""), "empty input; expected the header 'case,p0,v0,a0,target,vmax,amax,"
                          "dmax,jmax'");
  EXPECT_EQ(error_of("a,b,c\n"),
            "line 1: header is 'a,b,c'; expected 'case,p0,v0,a0,target,vmax,amax,dmax,jmax' "
            "(or with ',qmin,qmax')");
  EXPECT_EQ(error_of("\xef\xbb\xbf" + kHeader),
            "line 1: header is '\\xEF\\xBB\\xBFcase,p0,v0,a0,target,vmax,amax,dmax,jmax'; "
            "expected 'case,p0,v0,a0,target,vmax,amax,dmax,jmax' (or with ',qmin,qmax')");
}

TEST(BatchCsv, ReadsPositionRangeColumns) {
  const std::string header = std::string(kBatchHeaderWithRange) + "\n";
  const auto problems = parse_batch_csv(header + "a,0,0,0,1,1,1,1,1,-0.5,2\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_TRUE(problems[0].has_range);
  EXPECT_EQ(problems[0].range.q_min, -0.5);
  EXPECT_EQ(problems[0].range.q_max, 2.0);
  EXPECT_FALSE(parse_batch_csv(kHeader + "a,0,0,0,1,1,1,1,1\n")[0].has_range);
  EXPECT_EQ(error_of(header + "a,0,0,0,1,1,1,1,1,-0.5,0x2\n"),
            "line 2: qmax = '0x2' is not a decimal number");
  EXPECT_EQ(error_of(header + "a,0,0,0,1,1,1,1,1,nan,2\n"),
            "line 2: qmin = 'nan' is not a decimal number");
  EXPECT_EQ(
      error_of(header + "a,0,0,0,1,1,1,1,1\n"),
      "line 2: expected 11 fields (case,p0,v0,a0,target,vmax,amax,dmax,jmax,qmin,qmax), got 9");
}

}  // namespace
}  // namespace mla::otg
