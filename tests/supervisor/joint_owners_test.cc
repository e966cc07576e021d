// JointOwners: the supervisor's side of the ownership handshake — the owners at the start, a
// restarted controller accepted only once its joint's owner is gone or the joint lost, every
// other writer and every claim not accepted named for the verdict.
#include "supervisor/joint_owners.h"

#include <gtest/gtest.h>

namespace armloop::supervisor {
namespace {

WriterGuid guid(std::uint8_t b) {
  WriterGuid g{};
  g[0] = 0x01;
  g[1] = 0x0f;
  g[15] = b;
  return g;
}

JointOwners::Claim claim(std::uint64_t instance, std::uint8_t writer) {
  return {instance, guid(writer), static_cast<std::uint32_t>(1000 + instance), "host"};
}

TEST(JointOwnersTest, TheRunStartsWithEachJointsLatestClaim) {
  JointOwners o(2);
  EXPECT_FALSE(o.all_claimed());
  o.claim(0, claim(1, 10));
  o.claim(0, {5, WriterGuid{}, 0, ""});  // no writer GUID: not a claim
  EXPECT_FALSE(o.all_claimed());
  o.claim(1, claim(2, 20));
  o.claim(1, claim(3, 30));  // a second process before the start: the latest starts
  ASSERT_TRUE(o.all_claimed());
  const auto a = o.start();
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].joint, 0);
  EXPECT_EQ(a[0].claim.writer, guid(10));
  EXPECT_EQ(a[1].claim.instance, 3u);
  EXPECT_EQ(o.owner_id(1), writer_id(guid(30)));
  EXPECT_FALSE(o.owner_id(2).has_value());
  EXPECT_TRUE(o.problems().empty());
}

TEST(JointOwnersTest, AWriterThatDoesNotOwnItsJointIsCountedAndNamed) {
  JointOwners o(2);
  o.claim(0, claim(1, 10));
  o.claim(1, claim(2, 20));
  o.start();
  EXPECT_TRUE(o.note_command(0, guid(10)));
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(o.note_command(0, guid(99)));  // the intruder
  EXPECT_FALSE(o.note_command(1, guid(10)));  // joint 1's owner writing for joint 2
  EXPECT_FALSE(o.note_command(5, guid(10)));  // out of range: not a joint (the plant counts it)
  EXPECT_EQ(o.foreign_commands(), 4u);
  const auto p = o.problems();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(
      p[0].rfind("joint 1: 3 commands from writer 01.0f.00.00.00.00.00.00.00.00.00.00|0.0.0.63, "
                 "which does not own it (owner: controller instance 1 (pid 1001 on host, "
                 "writer 01.0f.",
                 0),
      0u)
      << p[0];
  EXPECT_EQ(p[1].rfind("joint 2: 1 command from writer", 0), 0u) << p[1];
}

TEST(JointOwnersTest, ARestartedControllerTakesItsJointOnlyOnceTheOwnerIsGoneOrLost) {
  JointOwners o(2);
  o.claim(0, claim(1, 10));
  o.claim(1, claim(2, 20));
  o.start();
  // A second process claims joint 1 while its owner is alive and in charge: not accepted.
  o.claim(0, claim(7, 70));
  EXPECT_TRUE(o.knows(0, 7));
  EXPECT_TRUE(o.knows(0, 1));
  EXPECT_FALSE(o.knows(0, 8));
  EXPECT_TRUE(o.accept_pending().empty());
  EXPECT_EQ(o.owner_id(0), writer_id(guid(10)));
  // The owner's process is gone: the claim is accepted, once.
  o.gone(0, 1);
  const auto a = o.accept_pending();
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].joint, 0);
  EXPECT_EQ(a[0].claim.instance, 7u);
  EXPECT_TRUE(o.accept_pending().empty());
  EXPECT_TRUE(o.note_command(0, guid(70)));
  // The former owner's late commands are named as such.
  EXPECT_FALSE(o.note_command(0, guid(10)));
  ASSERT_EQ(o.problems().size(), 1u);
  EXPECT_NE(o.problems()[0].find("does not own it any more (a former owner)"), std::string::npos);
  // Joint 2 lost (its controller stalled, alive): a restarted one is accepted.
  o.claim(1, claim(8, 80));
  EXPECT_TRUE(o.accept_pending().empty());
  o.set_lost_mask(0b10);
  ASSERT_EQ(o.accept_pending().size(), 1u);
  EXPECT_EQ(o.owner_id(1), writer_id(guid(80)));
}

TEST(JointOwnersTest, AClaimNeverAcceptedIsNamed) {
  JointOwners o(1);
  o.claim(0, claim(1, 10));
  o.start();
  o.claim(0, claim(4, 40));
  o.claim(0, claim(1, 10));  // the owner's READY again: changes nothing
  EXPECT_TRUE(o.accept_pending().empty());
  const auto p = o.problems();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].rfind("joint 1: controller instance 4 (pid 1004 on host, writer ", 0), 0u) << p[0];
  EXPECT_NE(p[0].find("claimed it while its owner was alive: not accepted"), std::string::npos);
  // A claimant that went away is forgotten.
  o.gone(0, 4);
  EXPECT_TRUE(o.problems().empty());
  // One that came once the joint was lost, but too late for the run (no accept_pending after
  // it): not a claim against an owner.
  o.claim(0, claim(5, 50));
  o.set_lost_mask(0b1);
  EXPECT_TRUE(o.problems().empty());
}

TEST(JointOwnersTest, GuidTextIsFastDdsSpelling) {
  WriterGuid g{};
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = static_cast<std::uint8_t>(i * 17);
  EXPECT_EQ(guid_text(g), "00.11.22.33.44.55.66.77.88.99.aa.bb|cc.dd.ee.ff");
  EXPECT_TRUE(is_null(WriterGuid{}));
  EXPECT_FALSE(is_null(g));
}

}  // namespace
}  // namespace armloop::supervisor
