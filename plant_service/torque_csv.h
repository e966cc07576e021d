// Rows of a torque file for open-loop replay: "t,tau1,...,taun", one row per plant step, an
// optional header line (any first line whose first field is not a number).
#pragma once

#include <istream>
#include <optional>
#include <string>

#include "common/joint_vector.h"

namespace armloop::plant {

struct TorqueRow {
  double t = 0.0;   // [s]
  JointVector tau;  // [N·m], n entries
};

class TorqueCsvReader {
 public:
  // `source` names the input in error messages ("stdin", a path).
  TorqueCsvReader(std::istream& in, std::string source, int joint_count);

  // The next data row, or nullopt at end of input. Throws InputError "source:line: reason" for a
  // row with the wrong number of fields, a field that is not a finite number, or a time that does
  // not advance.
  std::optional<TorqueRow> next();

  int line() const { return line_; }

 private:
  std::istream& in_;
  std::string source_;
  int joint_count_;
  int line_ = 0;
  std::optional<double> last_t_;
};

}  // namespace armloop::plant
