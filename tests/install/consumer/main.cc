// Uses the installed plant core, DDS types and protobuf types.
#include <cmath>
#include <cstdio>

#include "idl/armloopPubSubTypes.h"
#include "idl/scenario.pb.h"
#include "plant_service/plant.h"

int main() {
  armloop::plant::Plant plant(armloop::plant::ArmParams{}, armloop::JointVector::Zero(2),
                              armloop::JointVector::Zero(2));
  for (int k = 0; k < 100; ++k) plant.step(armloop::JointVector::Zero(2));
  armloop::msg::PlantState state;
  state.q()[0] = plant.state().q[0];
  armloop::scenario::Scenario scenario;
  scenario.set_name("consumer");
  const bool fell = state.q()[0] < 0.0;
  std::printf("consumer: q1 after 0.2 s = %.6f rad (%s), scenario '%s'\n", state.q()[0],
              fell ? "fell under gravity" : "did not fall", scenario.name().c_str());
  return fell ? 0 : 1;
}
