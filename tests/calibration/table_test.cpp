#include <gtest/gtest.h>

#include "fiberdem/calibration/table.hpp"

namespace fc = fiberdem::calibration;

TEST(Table, SkipsCommentsAndBlankLinesAndKeepsFileLines) {
  const auto r =
      fc::parse_table("# SYNTHETIC\n\noverlap_m, force_N\n1e-4,2\n  # c\n+2e-4 , 3.5\r\n", "f.csv",
                      {"overlap_m", "force_N"});
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.table.header_line, 3);
  ASSERT_EQ(r.table.rows.size(), 2u);
  EXPECT_EQ(r.table.row_lines[1], 6);
  EXPECT_DOUBLE_EQ(r.table.column("force_N")[1], 3.5);
  EXPECT_DOUBLE_EQ(r.table.column("overlap_m")[1], 2e-4);
  EXPECT_EQ(r.table.location(1), "f.csv:6");
}

TEST(Table, MissingColumnNamesFileHeaderLineAndColumn) {
  const auto r = fc::parse_table("#c\noverlap_m,force\n1,2\n", "f.csv", {"overlap_m", "force_N"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("f.csv:2: missing column 'force_N'"), std::string::npos) << r.error;
}

TEST(Table, NonNumericCellNamesLineAndColumn) {
  const auto r = fc::parse_table("a,b\n1,2\n3,x4\n", "f.csv", {"a"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("f.csv:3: column 'b': 'x4' is not a finite number"), std::string::npos)
      << r.error;
  EXPECT_FALSE(fc::parse_table("a\nnan\n", "f.csv", {"a"}).ok());
  EXPECT_FALSE(fc::parse_table("a\n1.5e\n", "f.csv", {"a"}).ok());
  EXPECT_FALSE(fc::parse_table("a\n\"1\"\n", "f.csv", {"a"}).ok());
}

TEST(Table, WrongCellCountIsAnError) {
  const auto r = fc::parse_table("a,b\n1,2\n3\n", "f.csv", {"a"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("f.csv:3: expected 2 cells"), std::string::npos) << r.error;
  EXPECT_FALSE(fc::parse_table("a,b\n1,2,\n", "f.csv", {"a"}).ok());  // trailing comma
}

TEST(Table, EmptyFileAndMissingFile) {
  EXPECT_FALSE(fc::parse_table("# only comments\n", "f.csv", {"a"}).ok());
  const auto r = fc::read_table("/nonexistent/dir/f.csv", {"a"});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("cannot open"), std::string::npos);
}
