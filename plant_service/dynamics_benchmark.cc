// armloop-bench-dynamics (Google Benchmark): the plant's forward dynamics q̈ = M⁻¹(τ − C q̇ − G)
// by armloop's closed form (ArmDynamics::acceleration) against the same computed with Orocos KDL
// (ChainDynParam's M, C q̇, G and an LDLT solve), and one RK4 step, for n = 2, 3 and 6 links.
// scripts/bench runs it; docs/performance.md has the figures.
#include <benchmark/benchmark.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <Eigen/Cholesky>

#include "plant_service/arm_dynamics.h"
#include "plant_service/plant.h"

namespace {

using armloop::JointVector;
using armloop::plant::ArmDynamics;
using armloop::plant::ArmParams;

ArmParams arm(int n) {
  ArmParams p;
  if (n == 2) return p;  // the paper's arm
  p.link_lengths.clear();
  p.link_masses.clear();
  for (int i = 0; i < n; ++i) {
    p.link_lengths.push_back(0.4 - 0.04 * i);
    p.link_masses.push_back(10.0 - 1.5 * i);
  }
  return p;
}

JointVector state(int n, double base) {
  JointVector v(n);
  for (int i = 0; i < n; ++i) v[i] = base + 0.1 * i;
  return v;
}

void ClosedFormAcceleration(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const ArmDynamics dyn(arm(n));
  const JointVector q = state(n, -0.7), qdot = state(n, 0.3), tau = state(n, 1.0);
  for (auto _ : st) {
    JointVector a = dyn.acceleration(q, qdot, tau, 0.0);
    benchmark::DoNotOptimize(a);
  }
}

void KdlAcceleration(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const ArmParams p = arm(n);
  KDL::Chain chain;
  for (int i = 0; i < n; ++i) {
    chain.addSegment(KDL::Segment(
        KDL::Joint(KDL::Joint::RotZ),
        KDL::Frame(KDL::Vector(p.link_lengths[static_cast<std::size_t>(i)], 0, 0)),
        KDL::RigidBodyInertia(p.link_masses[static_cast<std::size_t>(i)], KDL::Vector::Zero())));
  }
  KDL::ChainDynParam kdl(chain, KDL::Vector(0, -p.gravity, 0));
  const auto un = static_cast<unsigned>(n);
  KDL::JntArray q(un), qdot(un), c(un), g(un);
  KDL::JntSpaceInertiaMatrix m(un);
  Eigen::VectorXd tau(n);
  for (int i = 0; i < n; ++i) {
    q(static_cast<unsigned>(i)) = -0.7 + 0.1 * i;
    qdot(static_cast<unsigned>(i)) = 0.3 + 0.1 * i;
    tau[i] = 1.0 + 0.1 * i;
  }
  for (auto _ : st) {
    kdl.JntToMass(q, m);
    kdl.JntToCoriolis(q, qdot, c);
    kdl.JntToGravity(q, g);
    Eigen::VectorXd a = m.data.ldlt().solve(tau - c.data - g.data);
    benchmark::DoNotOptimize(a);
  }
}

void Rk4Step(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  armloop::plant::Plant plant(arm(n), state(n, -0.7), JointVector::Zero(n));
  const JointVector tau = state(n, 1.0);
  for (auto _ : st) {
    plant.step(tau);
    benchmark::DoNotOptimize(plant.state());
  }
}

}  // namespace

BENCHMARK(ClosedFormAcceleration)->Arg(2)->Arg(3)->Arg(6);
BENCHMARK(KdlAcceleration)->Arg(2)->Arg(3)->Arg(6);
BENCHMARK(Rk4Step)->Arg(2)->Arg(3)->Arg(6);
BENCHMARK_MAIN();
