#include "supervisor/scenario_loader.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/errors.h"

namespace armloop::supervisor {
namespace {

using google::protobuf::Message;
using google::protobuf::TextFormat;

class CollectFirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (first_.empty()) {
      first_ = std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
    }
  }
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

// Maps every parsed message to its location tree, so an error can name the line of any field.
void index_trees(const Message& msg, const TextFormat::ParseInfoTree* tree,
                 std::map<const Message*, const TextFormat::ParseInfoTree*>& out) {
  if (tree == nullptr) return;
  out[&msg] = tree;
  const auto* reflection = msg.GetReflection();
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  reflection->ListFields(msg, &fields);
  for (const auto* field : fields) {
    if (field->cpp_type() != google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) continue;
    if (field->is_map()) continue;
    if (field->is_repeated()) {
      for (int i = 0; i < reflection->FieldSize(msg, field); ++i) {
        index_trees(reflection->GetRepeatedMessage(msg, field, i), tree->GetTreeForNested(field, i),
                    out);
      }
    } else {
      index_trees(reflection->GetMessage(msg, field), tree->GetTreeForNested(field, -1), out);
    }
  }
}

}  // namespace

std::string read_scenario_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the scenario file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

RunConfig load_scenario(const std::string& path, std::optional<std::uint64_t> seed) {
  return parse_scenario(read_scenario_text(path), path, seed);
}

RunConfig parse_scenario(const std::string& text, const std::string& path,
                         std::optional<std::uint64_t> seed,
                         const std::function<void(scenario::Scenario&)>& edit) {
  scenario::Scenario proto;
  TextFormat::ParseInfoTree tree;
  CollectFirstError errors;
  TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&tree);
  if (!parser.ParseFromString(text, &proto)) {
    throw ConfigError(path + ":" + (errors.first().empty() ? "1: parse error" : errors.first()));
  }

  if (seed) proto.set_seed(*seed);
  if (edit) edit(proto);

  std::map<const Message*, const TextFormat::ParseInfoTree*> trees;
  index_trees(proto, &tree, trees);
  const Locator where = [&](const Message& parent, const std::string& field, int index,
                            const std::string&) {
    const auto it = trees.find(&parent);
    const auto* descriptor = parent.GetDescriptor()->FindFieldByName(field);
    if (it != trees.end() && descriptor != nullptr) {
      const int i = descriptor->is_repeated() ? std::max(index, 0) : -1;
      const auto loc = it->second->GetLocation(descriptor, i);
      if (loc.line >= 0) return path + ":" + std::to_string(loc.line + 1);
    }
    return path;  // the field is absent from the file
  };
  const std::string base = std::filesystem::path(path).parent_path().string();
  return resolve_scenario(proto, base.empty() ? "." : base, where);
}

}  // namespace armloop::supervisor
