#include "supervisor/run_writer.h"

#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace armloop::supervisor
