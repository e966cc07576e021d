#include "run_contract/scenario_file.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "common/errors.h"

namespace armloop::contract {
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

using TreeIndex = std::map<const Message*, const TextFormat::ParseInfoTree*>;

// Maps every parsed message to its location tree, so an error can name the line of any field.
void index_trees(const Message& msg, const TextFormat::ParseInfoTree* tree, TreeIndex& out) {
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

// Never moves once built: the index and the checker's locator point into the message and tree.
struct ScenarioSource::Parsed {
  scenario::Scenario proto;
  TextFormat::ParseInfoTree tree;
  TreeIndex trees;
  std::string path;
  std::unique_ptr<FieldCheck> check;
};

ScenarioSource ScenarioSource::parse(const std::string& text, const std::string& path,
                                     std::optional<std::uint64_t> seed,
                                     const std::function<void(scenario::Scenario&)>& edit) {
  auto parsed = std::make_shared<Parsed>();
  parsed->path = path;
  CollectFirstError errors;
  TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&parsed->tree);
  if (!parser.ParseFromString(text, &parsed->proto)) {
    throw ConfigError(path + ":" + (errors.first().empty() ? "1: parse error" : errors.first()));
  }
  if (seed) parsed->proto.set_seed(*seed);
  if (edit) edit(parsed->proto);
  index_trees(parsed->proto, &parsed->tree, parsed->trees);

  const Parsed* p = parsed.get();
  Locator where = [p](const Message& parent, const std::string& field, int index,
                      const std::string&) {
    const auto it = p->trees.find(&parent);
    const auto* descriptor = parent.GetDescriptor()->FindFieldByName(field);
    if (it != p->trees.end() && descriptor != nullptr) {
      const int i = descriptor->is_repeated() ? std::max(index, 0) : -1;
      const auto loc = it->second->GetLocation(descriptor, i);
      if (loc.line >= 0) return p->path + ":" + std::to_string(loc.line + 1);
    }
    return p->path;  // the field is absent from the file
  };
  const std::string base = std::filesystem::path(path).parent_path().string();
  parsed->check = std::make_unique<FieldCheck>(std::move(where), base.empty() ? "." : base);
  ScenarioSource source;
  source.parsed_ = std::move(parsed);
  return source;
}

const scenario::Scenario& ScenarioSource::proto() const { return parsed_->proto; }
const std::string& ScenarioSource::path() const { return parsed_->path; }
const FieldCheck& ScenarioSource::check() const { return *parsed_->check; }

std::string read_scenario_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the scenario file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace armloop::contract
