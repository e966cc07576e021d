#include "plant_service/torque_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "common/errors.h"

namespace armloop::plant {
namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream stream(line);
  while (std::getline(stream, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// Strict: the whole field must be a number.
std::optional<double> parse_number(const std::string& raw) {
  const std::string field = trim(raw);
  if (field.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size() || errno == ERANGE) return std::nullopt;
  return value;
}

}  // namespace

TorqueCsvReader::TorqueCsvReader(std::istream& in, std::string source, int joint_count)
    : in_(in), source_(std::move(source)), joint_count_(joint_count) {}

std::optional<TorqueRow> TorqueCsvReader::next() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (trim(line).empty()) continue;
    const auto fields = split_fields(line);
    const auto where = [&] { return source_ + ":" + std::to_string(line_) + ": "; };
    if (line_ == 1 && !fields.empty() && !parse_number(fields[0])) continue;  // header
    const auto expected = static_cast<std::size_t>(joint_count_) + 1;
    if (fields.size() != expected) {
      throw InputError(where() + "expected " + std::to_string(expected) + " fields (t," +
                       "tau1..tau" + std::to_string(joint_count_) + "), got " +
                       std::to_string(fields.size()));
    }
    TorqueRow row;
    row.tau.resize(joint_count_);
    for (std::size_t f = 0; f < fields.size(); ++f) {
      const auto value = parse_number(fields[f]);
      const std::string name = f == 0 ? "t" : "tau" + std::to_string(f);
      if (!value || !std::isfinite(*value)) {
        throw InputError(where() + "field " + name + " is not a finite number: '" +
                         trim(fields[f]) + "'");
      }
      if (f == 0) {
        row.t = *value;
      } else {
        row.tau[static_cast<Eigen::Index>(f - 1)] = *value;
      }
    }
    if (last_t_ && !(row.t > *last_t_)) {
      std::ostringstream msg;
      msg << where() << "time " << row.t << " s does not advance past " << *last_t_ << " s";
      throw InputError(msg.str());
    }
    last_t_ = row.t;
    return row;
  }
  return std::nullopt;
}

}  // namespace armloop::plant
