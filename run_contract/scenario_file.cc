#include "run_contract/scenario_file.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <vector>

#include "common/errors.h"
#include "common/input_file.h"
#include "run_contract/first_parse_error.h"

namespace armloop::contract {
namespace {

using google::protobuf::Message;
using google::protobuf::TextFormat;

// Where a message of the file is: its location tree, and the line (0-based) where it opens
// (the line of its field in the enclosing message; 0 for the file's top level).
struct Place {
  const TextFormat::ParseInfoTree* tree = nullptr;
  int line = 0;
};
using TreeIndex = std::map<const Message*, Place>;

// Maps every parsed message to its place, so an error can name the line of any field, and that of
// the enclosing message for a field the file leaves out.
void index_trees(const Message& msg, const TextFormat::ParseInfoTree* tree, int line,
                 TreeIndex& out) {
  if (tree == nullptr) return;
  out[&msg] = {tree, line};
  const auto* reflection = msg.GetReflection();
  std::vector<const google::protobuf::FieldDescriptor*> fields;
  reflection->ListFields(msg, &fields);
  for (const auto* field : fields) {
    if (field->cpp_type() != google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE) continue;
    if (field->is_map()) continue;
    if (field->is_repeated()) {
      for (int i = 0; i < reflection->FieldSize(msg, field); ++i) {
        index_trees(reflection->GetRepeatedMessage(msg, field, i), tree->GetTreeForNested(field, i),
                    std::max(tree->GetLocation(field, i).line, line), out);
      }
    } else {
      index_trees(reflection->GetMessage(msg, field), tree->GetTreeForNested(field, -1),
                  std::max(tree->GetLocation(field, -1).line, line), out);
    }
  }
}

// The 0-based line of the deepest message along `path` ("faults.script[0].kill_controller.x")
// that the file has, from the top-level message `root`; 0 when none.
int enclosing_line(const Message& root, const TreeIndex& trees, const std::string& path) {
  const Message* msg = &root;
  int line = 0;
  std::size_t start = 0;
  while (start < path.size()) {
    const std::size_t dot = path.find('.', start);
    const std::string part =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    start = dot == std::string::npos ? path.size() : dot + 1;
    const std::size_t bracket = part.find('[');
    const std::string name = part.substr(0, bracket);
    int index = -1;
    if (bracket != std::string::npos) index = std::atoi(part.c_str() + bracket + 1);
    const auto* field = msg->GetDescriptor()->FindFieldByName(name);
    if (field == nullptr ||
        field->cpp_type() != google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE ||
        field->is_map()) {
      break;
    }
    const auto* reflection = msg->GetReflection();
    const Message* next = nullptr;
    if (field->is_repeated()) {
      if (index < 0 || index >= reflection->FieldSize(*msg, field)) break;
      next = &reflection->GetRepeatedMessage(*msg, field, index);
    } else {
      if (!reflection->HasField(*msg, field)) break;
      next = &reflection->GetMessage(*msg, field);
    }
    const auto it = trees.find(next);
    if (it == trees.end()) break;
    msg = next;
    line = it->second.line;
  }
  return line;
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
  FirstParseError errors;
  TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.WriteLocationsTo(&parsed->tree);
  if (!parser.ParseFromString(text, &parsed->proto)) {
    throw ConfigError(path + ":" + (errors.first().empty() ? "1: parse error" : errors.first()));
  }
  if (seed) parsed->proto.set_seed(*seed);
  if (edit) edit(parsed->proto);
  index_trees(parsed->proto, &parsed->tree, 0, parsed->trees);

  const Parsed* p = parsed.get();
  // A field the file leaves out is named at the line of the nearest enclosing message the file
  // has (line 1 for the top level), so that every message carries a line.
  Locator where = [p](const Message& parent, const std::string& field, int index,
                      const std::string& field_path) {
    const auto* descriptor = parent.GetDescriptor()->FindFieldByName(field);
    if (const auto it = p->trees.find(&parent); it != p->trees.end()) {
      if (descriptor != nullptr) {
        const int i = descriptor->is_repeated() ? std::max(index, 0) : -1;
        const auto loc = it->second.tree->GetLocation(descriptor, i);
        if (loc.line >= 0) return p->path + ":" + std::to_string(loc.line + 1);
      }
      return p->path + ":" + std::to_string(it->second.line + 1);
    }
    // `parent` is not in the file (a default instance): its place is that of the deepest message
    // of `field_path` the file has.
    return p->path + ":" + std::to_string(enclosing_line(p->proto, p->trees, field_path) + 1);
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
  try {
    return read_input_file(path, kMaxScenarioBytes, "scenario file");
  } catch (const InputError& e) {
    throw ConfigError(e.what());  // a bad scenario file is bad input: exit 2, nothing started
  }
}

}  // namespace armloop::contract
