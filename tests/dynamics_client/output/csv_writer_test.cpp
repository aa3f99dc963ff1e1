#include "dynamics_client/output/csv_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "proto/message_file.h"

namespace bathyray {
namespace {

TEST(CsvWriterTest, NumbersReadBackExactly) {
  const std::string path = ::testing::TempDir() + "csv_writer_exact_test.csv";
  const double values[] = {0.1, 1.0 / 3.0, 29.99, -1e-300, 6.02214076e23, 1638.5511118293334};
  CsvWriter csv(path, "v");
  for (const double v : values) {
    csv.Add(v);
    csv.EndRow();
  }
  csv.Close();
  const std::string text = ReadFileBytes(path);
  size_t line_start = text.find('\n') + 1;
  for (const double v : values) {
    const size_t line_end = text.find('\n', line_start);
    ASSERT_NE(line_end, std::string::npos);
    const std::string cell = text.substr(line_start, line_end - line_start);
    EXPECT_EQ(std::stod(cell), v) << cell;
    line_start = line_end + 1;
  }
  EXPECT_EQ(text.substr(0, 10), "v\n0.1\n0.33");
}

TEST(CsvWriterTest, WritesHeaderAndRowsWithoutNegativeZero) {
  const std::string path = ::testing::TempDir() + "csv_writer_test.csv";
  CsvWriter csv(path, "a,b,c");
  csv.Add(-0.0).Add(uint64_t{7}).Add("x");
  csv.EndRow();
  csv.Add(2.5).Add(uint64_t{0}).Add("y");
  csv.EndRow();
  csv.Close();
  EXPECT_EQ(ReadFileBytes(path), "a,b,c\n0,7,x\n2.5,0,y\n");
}

TEST(CsvWriterTest, UnwritablePathIsNamed) {
  EXPECT_THROW(CsvWriter("/nonexistent_dir/x.csv", "a"), std::runtime_error);
}

}  // namespace
}  // namespace bathyray
