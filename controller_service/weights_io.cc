#include "controller_service/weights_io.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <fstream>
#include <optional>

#include "common/errors.h"
#include "common/input_file.h"
#include "idl/record.pb.h"
#include "run_contract/first_parse_error.h"

namespace armloop::controller {
namespace {

template <typename Matrix>
void put(const Matrix& m, google::protobuf::RepeatedField<double>* out) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out->Add(m(r, c));
  }
}

template <typename Matrix>
void get(const google::protobuf::RepeatedField<double>& in, Matrix& m, const std::string& path,
         const char* field) {
  if (in.size() != m.size()) {
    throw InputError(path + ": " + field + " has " + std::to_string(in.size()) +
                     " values, expected " + std::to_string(m.size()));
  }
  int i = 0;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) m(r, c) = in[i++];
  }
}

// The checkpoint in `text`, or InputError naming `path` with the parser's line and column.
record::WeightsCheckpoint parse_checkpoint(const std::string& text, const std::string& path) {
  record::WeightsCheckpoint ckpt;
  contract::FirstParseError errors;
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &ckpt)) {
    throw InputError(path + ":" + (errors.first().empty() ? "1: parse error" : errors.first()) +
                     " (not a WeightsCheckpoint in text format)");
  }
  return ckpt;
}

void expect_variant(const record::WeightsCheckpoint& ckpt, const std::string& variant,
                    const std::string& path) {
  if (ckpt.variant() != variant) {
    throw InputError(path + ": weights of variant '" + ckpt.variant() + "', the controller is '" +
                     variant + "'");
  }
}

std::string print(const record::WeightsCheckpoint& ckpt) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(ckpt, &text);
  return text;
}

// A neuro-PID's learned part into a checkpoint, and back (the sizes those of `base`).
void put_learned(const NeuroPid::Learned& l, record::WeightsCheckpoint& ckpt) {
  ckpt.set_phi_inputs(controller::DelayOrders::kPhiInputs);
  ckpt.set_psi_inputs(controller::DelayOrders::kPsiInputs);
  put(l.phi.w1, ckpt.mutable_phi_w1());
  put(l.phi.w2, ckpt.mutable_phi_w2());
  put(l.psi.w1, ckpt.mutable_psi_w1());
  put(l.psi.w2, ckpt.mutable_psi_w2());
  put(l.gains, ckpt.mutable_gains());
  put(l.theta, ckpt.mutable_theta());
}

NeuroPid::Learned get_learned(const record::WeightsCheckpoint& ckpt, NeuroPid::Learned l,
                              const std::string& path) {
  get(ckpt.phi_w1(), l.phi.w1, path, "phi_w1");
  get(ckpt.phi_w2(), l.phi.w2, path, "phi_w2");
  get(ckpt.psi_w1(), l.psi.w1, path, "psi_w1");
  get(ckpt.psi_w2(), l.psi.w2, path, "psi_w2");
  get(ckpt.gains(), l.gains, path, "gains");
  get(ckpt.theta(), l.theta, path, "theta");
  if (!l.phi.all_finite() || !l.psi.all_finite() || !l.gains.allFinite()) {
    throw InputError(path + ": non-finite weights");
  }
  return l;
}

}  // namespace

std::string format_controller_weights(const JointController& c, int joint,
                                      const std::string& scenario) {
  if (const auto* pid = dynamic_cast<const NeuroPid*>(&c)) {
    return format_weights(*pid, joint, scenario);
  }
  if (const auto* ff = dynamic_cast<const NeuroFf*>(&c))
    return format_weights(*ff, joint, scenario);
  return "";
}

std::string format_weights(const NeuroFf& ff, int joint, const std::string& scenario) {
  record::WeightsCheckpoint ckpt;
  const AccelerationModel& m = ff.model();
  ckpt.set_variant(ff.name());  // "neuro_ff", or "neuro_ff/adaptive" with its feedback's part
  ckpt.set_joint(static_cast<unsigned>(joint));
  ckpt.set_hidden_units(kFeedforwardHidden);
  ckpt.set_model_inputs(static_cast<unsigned>(m.features()));
  put(m.hidden_weights(), ckpt.mutable_model_w1());
  put(m.output_weights(), ckpt.mutable_model_w2());
  ckpt.set_input_gain(m.gain());
  if (const NeuroPid* fb = ff.adaptive_feedback()) put_learned(fb->learned(), ckpt);
  ckpt.set_scenario(scenario);
  return print(ckpt);
}

void parse_ff_weights(const std::string& text, const std::string& path, NeuroFf& ff) {
  const record::WeightsCheckpoint ckpt = parse_checkpoint(text, path);
  expect_variant(ckpt, ff.name(), path);
  const AccelerationModel& m = ff.model();
  if (ckpt.model_inputs() != static_cast<unsigned>(m.features())) {
    throw InputError(path + ": a model of " + std::to_string(ckpt.model_inputs()) +
                     " inputs, the controller's has " + std::to_string(m.features()) +
                     " (another arm, or inputs all/own)");
  }
  AccelerationModel::HiddenWeights w1 = m.hidden_weights();
  AccelerationModel::OutputWeights w2 = m.output_weights();
  get(ckpt.model_w1(), w1, path, "model_w1");
  get(ckpt.model_w2(), w2, path, "model_w2");
  // Everything is read before anything is restored: a bad file changes nothing.
  NeuroPid* fb = ff.adaptive_feedback();
  std::optional<NeuroPid::Learned> feedback;
  if (fb != nullptr) feedback = get_learned(ckpt, fb->learned(), path);
  if (!ff.restore_model(w1, w2, ckpt.input_gain())) {
    throw InputError(path + ": non-finite weights, or input_gain " +
                     std::to_string(ckpt.input_gain()) + " outside [gain_min, gain_max]");
  }
  if (feedback) fb->restore(*feedback);
}

std::string format_weights(const NeuroPid& pid, int joint, const std::string& scenario) {
  record::WeightsCheckpoint ckpt;
  ckpt.set_variant(pid.params().variant);
  ckpt.set_joint(static_cast<unsigned>(joint));
  ckpt.set_hidden_units(controller::kHiddenUnits);
  put_learned(pid.learned(), ckpt);
  ckpt.set_scenario(scenario);
  return print(ckpt);
}

void write_weights_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw InputError(path + ": cannot write the weight checkpoint");
}

std::string read_weights_text(const std::string& path) {
  return read_input_file(path, kMaxWeightsBytes, "weight checkpoint");
}

void save_weights(const std::string& path, const NeuroPid& pid, int joint,
                  const std::string& scenario) {
  write_weights_text(path, format_weights(pid, joint, scenario));
}

NeuroPid::Learned load_weights(const std::string& path, const NeuroPid& pid) {
  return parse_weights(read_weights_text(path), path, pid);
}

NeuroPid::Learned parse_weights(const std::string& text, const std::string& path,
                                const NeuroPid& pid) {
  const record::WeightsCheckpoint ckpt = parse_checkpoint(text, path);
  expect_variant(ckpt, pid.params().variant, path);
  return get_learned(ckpt, pid.learned(), path);
}

}  // namespace armloop::controller
