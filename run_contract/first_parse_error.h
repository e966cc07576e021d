// The protobuf text parser's first error as "line:column: message" (1-based), for the
// "file:line: reason" messages of every text file armloop reads (scenarios, weight checkpoints).
#pragma once

#include <google/protobuf/io/tokenizer.h>

#include <string>

namespace armloop::contract {

class FirstParseError : public google::protobuf::io::ErrorCollector {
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

}  // namespace armloop::contract
