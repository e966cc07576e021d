// ArmDynamics against Orocos KDL (a well-kept dynamics library): the closed form of the n-link
// point-mass arm must give KDL's M(q), C(q, q̇)q̇ and G(q) to round-off for n = 2, 3 and 6, with
// and without a payload (on the last link and on an inner one). KDL's chain: per link a revolute
// joint about z, a segment of length l_i along x, a point mass m_i at its distal end; gravity
// along -y.
#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <random>

#include "plant_service/arm_dynamics.h"

namespace armloop::plant {
namespace {

ArmParams arm(int n) {
  ArmParams p;
  p.link_lengths.clear();
  p.link_masses.clear();
  for (int i = 0; i < n; ++i) {
    p.link_lengths.push_back(0.5 - 0.04 * i);
    p.link_masses.push_back(10.0 - 1.2 * i);
  }
  return p;
}

KDL::Chain kdl_chain(const ArmParams& p, double payload_kg) {
  KDL::Chain chain;
  for (int i = 0; i < p.joint_count(); ++i) {
    const double l = p.link_lengths[static_cast<std::size_t>(i)];
    const double m =
        p.link_masses[static_cast<std::size_t>(i)] + (i == p.payload_index() ? payload_kg : 0.0);
    // KDL expresses a segment's inertia in its tip frame: the point mass sits at its origin (the
    // link's distal end), with no rotational inertia of its own.
    chain.addSegment(KDL::Segment(
        KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(l, 0, 0)),
        KDL::RigidBodyInertia(m, KDL::Vector(0, 0, 0), KDL::RotationalInertia(0, 0, 0, 0, 0, 0))));
  }
  return chain;
}

void expect_matches_kdl(const ArmParams& p, double payload_kg, std::uint64_t seed) {
  const ArmDynamics dyn(p);
  const KDL::Chain chain = kdl_chain(p, payload_kg);
  KDL::ChainDynParam kdl(chain, KDL::Vector(0, -p.gravity, 0));
  const int n = p.joint_count();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-4.0, 4.0);
  for (int trial = 0; trial < 50; ++trial) {
    JointVector q(n), qdot(n);
    KDL::JntArray kq(static_cast<unsigned>(n)), kqdot(static_cast<unsigned>(n));
    for (int i = 0; i < n; ++i) {
      q[i] = kq(static_cast<unsigned>(i)) = angle(rng);
      qdot[i] = kqdot(static_cast<unsigned>(i)) = rate(rng);
    }
    KDL::JntSpaceInertiaMatrix km(static_cast<unsigned>(n));
    KDL::JntArray kc(static_cast<unsigned>(n)), kg(static_cast<unsigned>(n));
    ASSERT_EQ(kdl.JntToMass(kq, km), 0);
    ASSERT_EQ(kdl.JntToCoriolis(kq, kqdot, kc), 0);
    ASSERT_EQ(kdl.JntToGravity(kq, kg), 0);
    const JointMatrix m = dyn.mass_matrix(q, payload_kg);
    const JointVector c = dyn.coriolis_torque(q, qdot, payload_kg);
    const JointVector g = dyn.gravity_torque(q, payload_kg);
    // Round-off relative to the size of the terms (M ~ 10 kg·m², C ~ 100 N·m, G ~ 500 N·m).
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        ASSERT_NEAR(m(i, j), km(static_cast<unsigned>(i), static_cast<unsigned>(j)), 1e-12 * 100)
            << "M(" << i << "," << j << ") n = " << n << " trial " << trial;
      }
      ASSERT_NEAR(c[i], kc(static_cast<unsigned>(i)), 1e-9) << "C q̇ [" << i << "] n = " << n;
      ASSERT_NEAR(g[i], kg(static_cast<unsigned>(i)), 1e-9) << "G[" << i << "] n = " << n;
    }
  }
}

TEST(ArmDynamicsKdlTest, PaperArmMatchesKdl) { expect_matches_kdl(ArmParams{}, 0.0, 1); }
TEST(ArmDynamicsKdlTest, PaperArmWithPayloadMatchesKdl) { expect_matches_kdl(ArmParams{}, 8.0, 2); }
TEST(ArmDynamicsKdlTest, ThreeLinksMatchKdl) { expect_matches_kdl(arm(3), 2.5, 3); }
TEST(ArmDynamicsKdlTest, SixLinksMatchKdl) { expect_matches_kdl(arm(6), 1.5, 4); }
TEST(ArmDynamicsKdlTest, PayloadOnAnInnerLinkMatchesKdl) {
  ArmParams p = arm(6);
  p.payload_link = 3;
  expect_matches_kdl(p, 4.0, 5);
}

}  // namespace
}  // namespace armloop::plant
