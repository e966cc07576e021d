#include "plant_service/torque_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "common/errors.h"

namespace armloop::plant {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& text, int n = 2) {
  std::istringstream in(text);
  TorqueCsvReader reader(in, "torques.csv", n);
  try {
    while (reader.next()) {
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TorqueCsvReaderTest, ReadsRowsAndSkipsAHeader) {
  std::istringstream in("t,tau1,tau2\n0,1.5,-2\n0.002, 3e1 ,4\n\n");
  TorqueCsvReader reader(in, "stdin", 2);
  auto row = reader.next();
  ASSERT_TRUE(row);
  EXPECT_EQ(row->t, 0.0);
  EXPECT_EQ(row->tau[0], 1.5);
  EXPECT_EQ(row->tau[1], -2.0);
  row = reader.next();
  ASSERT_TRUE(row);
  EXPECT_EQ(row->tau[0], 30.0);
  EXPECT_FALSE(reader.next());
}

TEST(TorqueCsvReaderTest, ErrorsNameTheLine) {
  EXPECT_THAT(error_of("t,tau1,tau2\n0,1,2\n0.002,1\n"), HasSubstr("torques.csv:3: expected 3"));
  EXPECT_THAT(error_of("0,1,2\n0.002,x,2\n"), HasSubstr("torques.csv:2: field tau1"));
  EXPECT_THAT(error_of("0,1,nan\n"), HasSubstr("torques.csv:1: field tau2"));
  EXPECT_THAT(error_of("0,1,2\n0,1,2\n"), HasSubstr("torques.csv:2: time 0 s does not advance"));
  EXPECT_THAT(error_of("0,1,2,3\n"), HasSubstr("torques.csv:1: expected 3 fields"));
  EXPECT_THAT(error_of("0,1,2\n0.002,1e999,2\n"), HasSubstr("torques.csv:2: field tau1"));
  EXPECT_THAT(error_of("0,1,2,\n"), HasSubstr("torques.csv:1: expected 3 fields"));
}

TEST(TorqueCsvReaderTest, HandlesAnyJointCount) {
  std::istringstream in("0,1,2,3,4,5,6\n");
  TorqueCsvReader reader(in, "stdin", 6);
  const auto row = reader.next();
  ASSERT_TRUE(row);
  EXPECT_EQ(row->tau.size(), 6);
  EXPECT_EQ(row->tau[5], 6.0);
}

}  // namespace
}  // namespace armloop::plant
