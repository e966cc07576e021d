// armloop's topics and their QoS: the one place the topic table of docs/interfaces.md is made
// true. Every writer and reader of a topic takes its QoS from here.
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <chrono>
#include <cstdint>
#include <string>

namespace armloop::dds {

namespace fdds = eprosima::fastdds::dds;

inline constexpr const char* kScenarioTopic = "armloop/scenario";       // RunScenario
inline constexpr const char* kStatusTopic = "armloop/status";           // ParticipantStatus
inline constexpr const char* kEventTopic = "armloop/events";            // ScenarioEvent
inline constexpr const char* kPlantStateTopic = "armloop/plant_state";  // PlantState
inline constexpr const char* kJointStateTopic = "armloop/joint_state";  // JointState
inline constexpr const char* kCommandTopic = "armloop/joint_command";   // JointCommand
// Joint i's state and commands travel in DDS partition "joint-<i>": the plant writes joint i's
// JointState and reads its JointCommands there, controller i reads and writes there only, so
// access control can grant controller i its own joint alone; recorders and monitors read every
// joint's with the wildcard. (Partitions, not a content filter on joint: Fast DDS 2.9 crashed in
// writer-side filtering when a controller's filtered reader came back after a restart.)
std::string joint_partition(int joint);
inline constexpr const char* kEveryJointPartition = "joint-*";
inline constexpr const char* kCheckpointTopic = "armloop/checkpoint";  // JointCheckpoint
// The supervisor's copy of each joint's latest checkpoint, which outlives the controller.
inline constexpr const char* kCheckpointStoreTopic = "armloop/checkpoint_store";
inline constexpr const char* kLoopStatisticsTopic = "armloop/loop_statistics";  // LoopStatistics
inline constexpr const char* kRecorderProgressTopic =
    "armloop/recorder_progress";  // RecorderProgress
// Lockstep: the plant waits before state k while k is more than this many steps ahead of the
// recorder's progress (half the loop writers' history depth: the recorder can lag no further).
inline constexpr std::uint32_t kRecorderWindowSteps = 200;
// The loop writers' history depth per instance (keep last: never blocks).
inline constexpr std::int32_t kLoopHistoryDepth = 500;

// Liveliness lease of every status writer: a process gone for longer is reported by name.
inline constexpr std::chrono::milliseconds kStatusLease{1000};

// Durable, one sample per instance (scenario, status, checkpoint): late joiners get the latest.
fdds::DataWriterQos durable_writer_qos();
fdds::DataReaderQos durable_reader_qos();
// Durable and every sample kept (events: a plant that starts late still sees all of them).
fdds::DataWriterQos event_writer_qos();
fdds::DataReaderQos event_reader_qos();
// The loop topics (state, commands with their diagnostics). Reliable, keep last
// kLoopHistoryDepth per instance: a writer never blocks, whatever a reader does (a reader that
// never takes, or stops acknowledging, loses what it missed, not the loop's time). The recorder's
// completeness is lockstep's flow control (RecorderProgress) and is counted (samples_lost).
// `keep_all`: readers that need every sample (recorder, controllers, the plant's command gate);
// otherwise the newest sample per instance.
fdds::DataWriterQos loop_writer_qos();
fdds::DataReaderQos loop_reader_qos(bool keep_all);
// The plant's LoopStatistics writer: as loop_writer_qos, the last 64 samples kept.
fdds::DataWriterQos statistics_writer_qos();
// The plant's JointState writer: reliable, keep last 500 per joint, never blocks the plant.
fdds::DataWriterQos joint_state_writer_qos();
// RecorderProgress: reliable, volatile, the newest sample only (writer and reader).
fdds::DataWriterQos progress_writer_qos();
fdds::DataReaderQos progress_reader_qos();
// Status writers with the liveliness lease above.
fdds::DataWriterQos status_writer_qos();
fdds::DataReaderQos status_reader_qos();
// Adds a deadline (freerun command stream: a controller silent for longer is late).
void set_deadline(fdds::DataWriterQos& qos, std::chrono::microseconds period);
void set_deadline(fdds::DataReaderQos& qos, std::chrono::microseconds period);

}  // namespace armloop::dds
