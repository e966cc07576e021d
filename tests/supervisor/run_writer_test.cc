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
    record::RecordColumns table;
    ASSERT_TRUE(
        google::protobuf::util::JsonStringToMessage(record_columns_json(joints), &table).ok());
    const std::vector<std::string> header = split(record_csv_header(joints));
    ASSERT_EQ(table.columns_size(), static_cast<int>(header.size()));
    EXPECT_EQ(header.size(), 2u + 15u * static_cast<std::size_t>(joints));
    for (int c = 0; c < table.columns_size(); ++c) {
      const record::RecordColumn& col = table.columns(c);
      EXPECT_EQ(col.name(), header[static_cast<std::size_t>(c)]);
      EXPECT_FALSE(col.unit().empty()) << col.name();
      EXPECT_FALSE(col.meaning().empty()) << col.name();
    }
    EXPECT_EQ(table.columns(1).name(), "q1");
    EXPECT_EQ(table.columns(1).unit(), "rad");
    EXPECT_EQ(table.columns(1).joint(), 1u);
    EXPECT_EQ(table.columns(table.columns_size() - 1).name(), "payload_kg");
    EXPECT_EQ(table.columns(table.columns_size() - 1).joint(), 0u);
  }
  // The sign convention, where the data is.
  EXPECT_NE(record_columns_json(1).find("ε = q − q_d"), std::string::npos);
}

TEST(RunWriter, ColumnsJsonIsTheSameBytesEveryTime) {
  EXPECT_EQ(record_columns_json(2), record_columns_json(2));
}

}  // namespace
}  // namespace armloop::supervisor
