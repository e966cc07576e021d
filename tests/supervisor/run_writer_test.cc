#include "supervisor/run_writer.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "idl/record.pb.h"

namespace armloop::supervisor {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) out.push_back(cell);
  return out;
}

// issue 21: record.csv's header had no units, and the sign of ε and of the gains was in the docs
// only. columns.json names every column of the header, in its order, with a unit and a meaning.
TEST(RunWriter, ColumnsJsonDescribesEveryColumnOfTheHeaderInOrder) {
  for (const int joints : {2, 6}) {
    for (const bool with_sensitivity : {false, true}) {
      record::RunColumns all;
      ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(
                      record_columns_json(joints, with_sensitivity), &all)
                      .ok());
      ASSERT_EQ(all.files_size(), with_sensitivity ? 2 : 1);
      const std::vector<std::string> headers[] = {split(record_csv_header(joints)),
                                                  split(sensitivity_csv_header(joints))};
      for (int f = 0; f < all.files_size(); ++f) {
        const record::RecordColumns& table = all.files(f);
        const std::vector<std::string>& header = headers[f];
        EXPECT_EQ(table.file().rfind(f == 0 ? "record.csv:" : "sensitivity.csv:", 0), 0u);
        ASSERT_EQ(table.columns_size(), static_cast<int>(header.size()));
        for (int c = 0; c < table.columns_size(); ++c) {
          const record::RecordColumn& col = table.columns(c);
          EXPECT_EQ(col.name(), header[static_cast<std::size_t>(c)]);
          EXPECT_FALSE(col.unit().empty()) << col.name();
          EXPECT_FALSE(col.meaning().empty()) << col.name();
        }
      }
      const record::RecordColumns& table = all.files(0);
      EXPECT_EQ(table.columns_size(), 2 + 14 * joints);
      EXPECT_EQ(table.columns(1).name(), "q1");
      EXPECT_EQ(table.columns(1).unit(), "rad");
      EXPECT_EQ(table.columns(1).joint(), 1u);
      EXPECT_EQ(table.columns(table.columns_size() - 1).name(), "payload_kg");
      EXPECT_EQ(table.columns(table.columns_size() - 1).joint(), 0u);
    }
  }
  // The sign convention, where the data is.
  EXPECT_NE(record_columns_json(1).find("ε = q − q_d"), std::string::npos);
}

// issue 21: the analysis probe (the plant's ∂q(k+1)/∂u(k), in-process only) is not a column of
// record.csv, which holds what every mode records; it goes to sensitivity.csv, t and one column
// per joint.
TEST(RunWriter, TheSensitivityProbeIsAFileOfItsOwn) {
  EXPECT_EQ(record_csv_header(2).find("sens_true"), std::string::npos);
  EXPECT_EQ(sensitivity_csv_header(2), "t,sens_true1,sens_true2");
}

TEST(RunWriter, ColumnsJsonIsTheSameBytesEveryTime) {
  EXPECT_EQ(record_columns_json(2), record_columns_json(2));
}

// record.csv's numbers are printed by std::to_chars (precision 17) since 2026-12-22, by
// snprintf("%.17g") before: the same characters, so that records made before and after compare
// byte for byte. Specials, extremes, and 2·10^5 values of random bits and of random magnitudes.
TEST(RunWriter, NumbersPrintAsPrintfsPercent17g) {
  using limits = std::numeric_limits<double>;
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.57,
                                0.1,
                                1e-300,
                                limits::denorm_min(),
                                -limits::denorm_min(),
                                limits::min(),
                                limits::max(),
                                -limits::max(),
                                limits::infinity(),
                                -limits::infinity(),
                                std::nan(""),
                                -std::nan(""),
                                123456789012345678.0,
                                2.5e-5,
                                1e16,
                                1e17,
                                9.999999999999999e22};
  std::mt19937_64 rng(22);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    values.push_back(v);
    values.push_back(
        std::ldexp(static_cast<double>(rng() % 1000003) / 7.0, static_cast<int>(rng() % 80) - 40));
  }
  for (const double v : values) {
    char expected[64];
    std::snprintf(expected, sizeof expected, "%.17g", v);
    std::string line;
    append_csv_number(line, v);
    ASSERT_EQ(line, expected);
  }
}

}  // namespace
}  // namespace armloop::supervisor
