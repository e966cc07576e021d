#include "run_contract/field_check.h"

#include <filesystem>
#include <sstream>

#include "common/errors.h"

namespace armloop::contract {

void FieldCheck::fail(const google::protobuf::Message& parent, const std::string& field, int index,
                      const std::string& path, const std::string& reason) const {
  throw ConfigError(at(parent, field, index, path) + ": " + reason);
}

std::string FieldCheck::num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string FieldCheck::path_of(const std::string& p) const {
  if (p.empty()) return p;
  const std::filesystem::path fp(p);
  return fp.is_absolute() ? p : (std::filesystem::path(base_) / fp).lexically_normal().string();
}

}  // namespace armloop::contract
