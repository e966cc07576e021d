#include "run_contract/param_table.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>
#include <utility>

namespace armloop::contract {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

template <typename T>
constexpr ParamType type_of() {
  if constexpr (std::is_same_v<T, double>) {
    return ParamType::kDouble;
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    return ParamType::kUInt32;
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return ParamType::kUInt64;
  } else if constexpr (std::is_same_v<T, bool>) {
    return ParamType::kBool;
  } else {
    static_assert(std::is_same_v<T, std::string>, "a parameter is a number, a bool or a string");
    return ParamType::kString;
  }
}

const char* type_name(ParamType t) {
  switch (t) {
    case ParamType::kDouble:
      return "double";
    case ParamType::kUInt32:
      return "uint32";
    case ParamType::kUInt64:
      return "uint64";
    case ParamType::kBool:
      return "bool";
    case ParamType::kString:
      return "string";
  }
  return "?";
}

FieldDescriptor::CppType cpp_type_of(ParamType t) {
  switch (t) {
    case ParamType::kDouble:
      return FieldDescriptor::CPPTYPE_DOUBLE;
    case ParamType::kUInt32:
      return FieldDescriptor::CPPTYPE_UINT32;
    case ParamType::kUInt64:
      return FieldDescriptor::CPPTYPE_UINT64;
    case ParamType::kBool:
      return FieldDescriptor::CPPTYPE_BOOL;
    case ParamType::kString:
      return FieldDescriptor::CPPTYPE_STRING;
  }
  return FieldDescriptor::CPPTYPE_MESSAGE;
}

std::string integer_text(double v) { return std::to_string(static_cast<long long>(v)); }

// A bound's value as text: messages print numbers as FieldCheck does and the joint count's
// value; the docs print doc numbers and "n".
std::string bound_value_text(const ParamSpec& spec, const Bound& b, const RunLimits* limits) {
  switch (b.ref) {
    case BoundRef::kDuration:
      return "duration_s";
    case BoundRef::kJoints:
      return limits != nullptr ? std::to_string(limits->joints) : "n";
    case BoundRef::kNumber:
      break;
  }
  if (spec.integer()) return integer_text(b.value);
  return limits != nullptr ? FieldCheck::num(b.value) : doc_number(b.value);
}

// Whether `v` passes the bounds of `spec`, the run quantities taken from `limits` (null: a
// quantity bound always passes, for table_problems).
bool within(const ParamSpec& spec, double v, const RunLimits* limits) {
  if (spec.type == ParamType::kDouble && !std::isfinite(v)) return false;
  const auto value_of = [&](const Bound& b, bool* known) {
    *known = true;
    switch (b.ref) {
      case BoundRef::kDuration:
        if (limits == nullptr) break;
        if (std::isnan(limits->duration_s)) {
          throw std::logic_error(std::string(spec.field) + ": a bound is duration_s, not given");
        }
        return limits->duration_s;
      case BoundRef::kJoints:
        if (limits == nullptr) break;
        if (limits->joints <= 0) {
          throw std::logic_error(std::string(spec.field) +
                                 ": a bound is the joint count, not given");
        }
        return static_cast<double>(limits->joints);
      case BoundRef::kNumber:
        return b.value;
    }
    *known = false;
    return 0.0;
  };
  bool known = false;
  if (spec.lo.any()) {
    const double lo = value_of(spec.lo, &known);
    if (known && (spec.lo.end == Bound::End::kOpen ? !(v > lo) : !(v >= lo))) return false;
  }
  if (spec.hi.any()) {
    const double hi = value_of(spec.hi, &known);
    if (known && (spec.hi.end == Bound::End::kOpen ? !(v < hi) : !(v <= hi))) return false;
  }
  return true;
}

std::string escape_cell(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string code(const std::string& s) { return "`" + s + "`"; }

std::string proto_type_text(const FieldDescriptor& f) {
  if (f.is_map()) {
    const Descriptor* entry = f.message_type();
    return std::string("map<") + entry->map_key()->type_name() + ", " +
           entry->map_value()->type_name() + ">";
  }
  std::string t = f.cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE ? f.message_type()->name()
                                                                   : std::string(f.type_name());
  if (f.is_repeated()) return "repeated " + t;
  if (f.has_optional_keyword()) return "optional " + t;
  if (f.real_containing_oneof() != nullptr) {
    return "one of " + code(f.real_containing_oneof()->name()) + ": " + t;
  }
  return t;
}

// Every message reachable from `root`, in the order a depth-first walk of the fields meets them,
// with the places it appears at ("arm.links[]").
struct Walk {
  std::vector<const Descriptor*> order;
  std::map<const Descriptor*, std::vector<std::string>> paths;

  void visit(const Descriptor* d, const std::string& path) {
    const bool seen = paths.count(d) > 0;
    paths[d].push_back(path);
    if (seen) return;
    order.push_back(d);
    for (int i = 0; i < d->field_count(); ++i) {
      const FieldDescriptor* f = d->field(i);
      if (f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE || f->is_map()) continue;
      visit(f->message_type(),
            (path.empty() ? "" : path + ".") + f->name() + (f->is_repeated() ? "[]" : ""));
    }
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Reading

ParamReader::ParamReader(const FieldCheck& check, const Message& msg, std::string path,
                         RunLimits limits)
    : check_(check), msg_(msg), path_(std::move(path)), limits_(limits) {}

ParamReader& ParamReader::in_element(const Message& parent, std::string field, int index) {
  element_parent_ = &parent;
  element_field_ = std::move(field);
  element_index_ = index;
  return *this;
}

const FieldDescriptor& ParamReader::field(const ParamSpec& spec) const {
  const FieldDescriptor* f = msg_.GetDescriptor()->FindFieldByName(spec.field);
  if (f == nullptr) {
    throw std::logic_error("parameter table: " + msg_.GetDescriptor()->full_name() +
                           " has no field '" + spec.field + "'");
  }
  if (f->cpp_type() != cpp_type_of(spec.type)) {
    throw std::logic_error("parameter table: " + f->full_name() + " is a " + f->type_name() +
                           ", the table says " + type_name(spec.type));
  }
  return *f;
}

bool ParamReader::has(const ParamSpec& spec) const {
  const FieldDescriptor& f = field(spec);
  const auto* r = msg_.GetReflection();
  return f.is_repeated() ? r->FieldSize(msg_, &f) > 0 : r->HasField(msg_, &f);
}

int ParamReader::size(const ParamSpec& spec) const {
  const FieldDescriptor& f = field(spec);
  const auto* r = msg_.GetReflection();
  if (f.is_repeated()) return r->FieldSize(msg_, &f);
  return r->HasField(msg_, &f) ? 1 : 0;
}

template <typename T>
std::optional<T> ParamReader::get(const ParamSpec& spec, int index) const {
  if (spec.type != type_of<T>()) {
    throw std::logic_error(std::string("parameter table: ") + spec.field + " is read as " +
                           type_name(type_of<T>()) + ", the table says " + type_name(spec.type));
  }
  const FieldDescriptor& f = field(spec);
  const auto* r = msg_.GetReflection();
  if (f.is_repeated() != (index >= 0)) {
    throw std::logic_error(std::string("parameter table: ") + spec.field +
                           (f.is_repeated() ? " is a list: read an element" : " is not a list"));
  }
  if (f.is_repeated()) {
    if (index >= r->FieldSize(msg_, &f)) return std::nullopt;
    if constexpr (std::is_same_v<T, double>) {
      return r->GetRepeatedDouble(msg_, &f, index);
    } else if constexpr (std::is_same_v<T, std::uint32_t>) {
      return r->GetRepeatedUInt32(msg_, &f, index);
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      return r->GetRepeatedUInt64(msg_, &f, index);
    } else if constexpr (std::is_same_v<T, bool>) {
      return r->GetRepeatedBool(msg_, &f, index);
    } else {
      return r->GetRepeatedString(msg_, &f, index);
    }
  }
  if (!r->HasField(msg_, &f)) return std::nullopt;
  if constexpr (std::is_same_v<T, double>) {
    return r->GetDouble(msg_, &f);
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    return r->GetUInt32(msg_, &f);
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return r->GetUInt64(msg_, &f);
  } else if constexpr (std::is_same_v<T, bool>) {
    return r->GetBool(msg_, &f);
  } else {
    return r->GetString(msg_, &f);
  }
}

template <typename T>
std::optional<T> ParamReader::read_optional(const ParamSpec& spec, int index) const {
  std::optional<T> v = get<T>(spec, index);
  if constexpr (!std::is_same_v<T, std::string>) {
    if (v) check(spec, static_cast<double>(*v), index);
  }
  return v;
}

template <typename T>
T ParamReader::read(const ParamSpec& spec, int index) const {
  if (std::optional<T> v = read_optional<T>(spec, index)) return *v;
  if (index >= 0) {
    throw std::logic_error(std::string("parameter table: ") + spec.field + "[" +
                           std::to_string(index) + "] is beyond the list");
  }
  switch (spec.def.kind) {
    case ParamDefault::Kind::kValue:
      if constexpr (std::is_same_v<T, std::string>) {
        return spec.def.text;
      } else if constexpr (std::is_same_v<T, bool>) {
        return spec.def.value != 0.0;
      } else {
        return static_cast<T>(spec.def.value);
      }
    case ParamDefault::Kind::kRequired:
      if constexpr (!std::is_same_v<T, std::string>) {
        // A proto3 number without presence is "unset" at zero: the zero is what the file says.
        if (!field(spec).has_presence()) {
          check(spec, 0.0, index);
          return T{};
        }
      }
      fail(spec, "required (" + std::string(spec.doc) + ")", index);
    case ParamDefault::Kind::kNone:
    case ParamDefault::Kind::kComputed:
    case ParamDefault::Kind::kPreset:
      break;
  }
  throw std::logic_error(std::string("parameter table: ") + spec.field +
                         " has no fixed default: read it with read_optional");
}

void ParamReader::check(const ParamSpec& spec, double v, int index) const {
  if (within(spec, v, &limits_)) return;
  const std::string got = spec.integer() ? integer_text(v) : FieldCheck::num(v);
  fail(spec, "must be " + bounds_text(spec, &limits_) + ", got " + got, index);
}

void ParamReader::fail(const ParamSpec& spec, const std::string& reason, int index) const {
  if (element_parent_ != nullptr && !has(spec)) {
    check_.fail(*element_parent_, element_field_, element_index_, path_of(spec, index), reason);
  }
  check_.fail(msg_, spec.field, index, path_of(spec, index), reason);
}

std::string ParamReader::path_of(const ParamSpec& spec, int index) const {
  std::string p = (path_.empty() ? "" : path_ + ".") + spec.field;
  if (index >= 0) p += "[" + std::to_string(index) + "]";
  return p;
}

template std::optional<double> ParamReader::get<double>(const ParamSpec&, int) const;
template std::optional<std::uint32_t> ParamReader::get<std::uint32_t>(const ParamSpec&, int) const;
template std::optional<std::uint64_t> ParamReader::get<std::uint64_t>(const ParamSpec&, int) const;
template std::optional<bool> ParamReader::get<bool>(const ParamSpec&, int) const;
template std::optional<std::string> ParamReader::get<std::string>(const ParamSpec&, int) const;
template std::optional<double> ParamReader::read_optional<double>(const ParamSpec&, int) const;
template std::optional<std::uint32_t> ParamReader::read_optional<std::uint32_t>(const ParamSpec&,
                                                                                int) const;
template std::optional<std::uint64_t> ParamReader::read_optional<std::uint64_t>(const ParamSpec&,
                                                                                int) const;
template std::optional<bool> ParamReader::read_optional<bool>(const ParamSpec&, int) const;
template std::optional<std::string> ParamReader::read_optional<std::string>(const ParamSpec&,
                                                                            int) const;
template double ParamReader::read<double>(const ParamSpec&, int) const;
template std::uint32_t ParamReader::read<std::uint32_t>(const ParamSpec&, int) const;
template std::uint64_t ParamReader::read<std::uint64_t>(const ParamSpec&, int) const;
template bool ParamReader::read<bool>(const ParamSpec&, int) const;
template std::string ParamReader::read<std::string>(const ParamSpec&, int) const;

// ---------------------------------------------------------------------------------------------
// Text

std::string bounds_text(const ParamSpec& spec, const RunLimits* limits) {
  if (!spec.number() || spec.type == ParamType::kBool) return "";
  const bool lo = spec.lo.any();
  const bool hi = spec.hi.any();
  if (!lo && !hi) return spec.integer() ? "" : "finite";
  std::string text;
  const std::string l = lo ? bound_value_text(spec, spec.lo, limits) : "";
  const std::string h = hi ? bound_value_text(spec, spec.hi, limits) : "";
  const bool lo_open = spec.lo.end == Bound::End::kOpen;
  const bool hi_open = spec.hi.end == Bound::End::kOpen;
  if (lo && hi) {
    if (spec.integer()) {
      text = l + ".." + h;
    } else {
      text = std::string(limits != nullptr ? "in " : "") + (lo_open ? "(" : "[") + l + ", " + h +
             (hi_open ? ")" : "]");
    }
  } else if (lo) {
    text = std::string(lo_open ? "> " : ">= ") + l;
  } else {
    text = std::string(hi_open ? "< " : "<= ") + h;
  }
  const bool names_duration =
      spec.lo.ref == BoundRef::kDuration || spec.hi.ref == BoundRef::kDuration;
  if (limits != nullptr && *spec.unit != '\0' && !names_duration)
    text += " " + std::string(spec.unit);
  return text;
}

std::string doc_number(double v) {
  if (v == 0.0) return "0";
  char buf[64];
  if (std::fabs(v) < 1e-3 || std::fabs(v) >= 1e6) {
    // The shortest mantissa that gives the number back, as the paper writes it: 5e-4, 1e-8.
    for (int p = 0; p <= 16; ++p) {
      std::snprintf(buf, sizeof buf, "%.*e", p, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    std::string s = buf;
    const auto e = s.find('e');
    std::string mantissa = s.substr(0, e);
    std::string exponent = s.substr(e + 1);
    const bool negative = exponent[0] == '-';
    exponent = exponent.substr(exponent[0] == '-' || exponent[0] == '+' ? 1 : 0);
    while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
    return mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

std::string default_text(const ParamSpec& spec) {
  const ParamDefault& d = spec.def;
  const std::string text = d.text;
  const auto number = [&](double v) {
    if (spec.type == ParamType::kBool) return std::string(v != 0.0 ? "true" : "false");
    return spec.integer() ? integer_text(v) : doc_number(v);
  };
  switch (d.kind) {
    case ParamDefault::Kind::kValue:
      if (!spec.number()) return code("\"" + text + "\"");
      return text.empty() ? number(d.value) : text;
    case ParamDefault::Kind::kRequired:
      return "required";
    case ParamDefault::Kind::kNone:
      return "none (" + text + ")";
    case ParamDefault::Kind::kComputed:
      return text;
    case ParamDefault::Kind::kPreset:
      if (!spec.number()) return text;
      return number(d.value) + (text.empty() ? "" : " (paper), " + text);
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
// Checks of the tables against the messages

std::vector<std::string> table_problems(const ParamTable& table,
                                        const google::protobuf::DescriptorPool& pool) {
  std::vector<std::string> problems;
  const Descriptor* msg = pool.FindMessageTypeByName(table.message);
  const std::string where = std::string(table.message) + " (" + table.resolver + ")";
  if (msg == nullptr) return {where + ": no such message"};
  const Descriptor* map_entry = nullptr;
  if (table.map_field != nullptr) {
    const FieldDescriptor* f = msg->FindFieldByName(table.map_field);
    if (f == nullptr || !f->is_map()) {
      return {where + ": no map field '" + table.map_field + "'"};
    }
    map_entry = f->message_type();
    if (map_entry->map_key()->cpp_type() != FieldDescriptor::CPPTYPE_STRING) {
      problems.push_back(where + ": " + table.map_field + "'s keys are not strings");
    }
  }
  std::set<std::string> names;
  for (const ParamSpec& spec : table) {
    const std::string name = where + ": " + spec.field;
    if (!names.insert(spec.field).second) problems.push_back(name + ": declared twice");
    const FieldDescriptor* f =
        map_entry != nullptr ? map_entry->map_value() : msg->FindFieldByName(spec.field);
    if (f == nullptr) {
      problems.push_back(name + ": no such field");
      continue;
    }
    if (f->cpp_type() != cpp_type_of(spec.type)) {
      problems.push_back(name + ": the field is a " + f->type_name() + ", the table says " +
                         type_name(spec.type));
      continue;
    }
    if (*spec.doc == '\0') problems.push_back(name + ": no doc");
    if (!spec.number() && (spec.lo.any() || spec.hi.any())) {
      problems.push_back(name + ": a string has no bounds (say the rule)");
    }
    if (spec.integer() && (spec.lo.end == Bound::End::kOpen || spec.hi.end == Bound::End::kOpen)) {
      problems.push_back(name + ": an integer's bounds are closed (1..1000, >= 1)");
    }
    if (spec.lo.any() && spec.hi.any() && spec.lo.ref == BoundRef::kNumber &&
        spec.hi.ref == BoundRef::kNumber && !(spec.lo.value < spec.hi.value)) {
      problems.push_back(name + ": the lower bound is not below the upper");
    }
    const ParamDefault& d = spec.def;
    const bool presence = map_entry == nullptr && f->has_presence();
    switch (d.kind) {
      case ParamDefault::Kind::kValue:
        // A proto3 number without presence may give its zero a meaning of its own (`text`).
        if (spec.number() && !within(spec, d.value, nullptr) &&
            !(!presence && d.value == 0.0 && *d.text != '\0')) {
          problems.push_back(name + ": the default " + doc_number(d.value) +
                             " is outside the bounds");
        }
        break;
      case ParamDefault::Kind::kRequired:
        if (spec.number() && !presence && !f->is_repeated() && within(spec, 0.0, nullptr)) {
          problems.push_back(name +
                             ": required, but its zero (what an unset proto3 field "
                             "reads) passes the bounds");
        }
        break;
      case ParamDefault::Kind::kNone:
      case ParamDefault::Kind::kComputed:
        if (*d.text == '\0') problems.push_back(name + ": say what the default is");
        break;
      case ParamDefault::Kind::kPreset:
        if (spec.number() && !within(spec, d.value, nullptr)) {
          problems.push_back(name + ": the preset " + doc_number(d.value) +
                             " is outside the bounds");
        }
        if (!spec.number() && *d.text == '\0') problems.push_back(name + ": say the presets");
        break;
    }
  }
  return problems;
}

std::vector<std::string> coverage_problems(const Descriptor& root,
                                           const std::vector<ParamTable>& tables,
                                           const std::vector<StructuralField>& structure) {
  Walk walk;
  walk.visit(&root, "");
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> covered;
  std::set<std::string> reachable;
  for (const Descriptor* d : walk.order) reachable.insert(d->full_name());
  std::vector<std::string> problems;
  for (const ParamTable& t : tables) {
    if (reachable.count(t.message) == 0) {
      problems.push_back(std::string(t.message) + " (" + t.resolver +
                         "): not a message of the scenario");
    }
    if (t.map_field != nullptr) {
      covered[{t.message, t.map_field}].push_back(std::string("the key table of ") + t.resolver);
      continue;
    }
    for (const ParamSpec& s : t) {
      covered[{t.message, s.field}].push_back(std::string("the table of ") + t.resolver);
    }
  }
  for (const StructuralField& s : structure) {
    covered[{s.message, s.field}].push_back("the structural fields");
  }
  for (const Descriptor* d : walk.order) {
    for (int i = 0; i < d->field_count(); ++i) {
      const auto key = std::make_pair(d->full_name(), d->field(i)->name());
      const auto it = covered.find(key);
      if (it == covered.end()) {
        problems.push_back(d->field(i)->full_name() +
                           ": in no parameter table and not a structural field");
        continue;
      }
      if (it->second.size() > 1) {
        std::string in;
        for (const auto& w : it->second) in += (in.empty() ? "" : ", ") + w;
        problems.push_back(d->field(i)->full_name() + ": declared more than once (" + in + ")");
      }
      covered.erase(it);
    }
  }
  for (const auto& [key, where] : covered) {
    if (reachable.count(key.first) > 0) {
      problems.push_back(key.first + "." + key.second + " (" + where.front() + "): no such field");
    }
  }
  return problems;
}

// ---------------------------------------------------------------------------------------------
// The page

void write_param_markdown(std::ostream& out, const Descriptor& root,
                          const std::vector<ParamTable>& tables,
                          const std::vector<StructuralField>& structure,
                          const std::string& preamble) {
  std::vector<std::string> problems = coverage_problems(root, tables, structure);
  for (const ParamTable& t : tables) {
    for (std::string& p : table_problems(t, *root.file()->pool())) problems.push_back(p);
  }
  if (!problems.empty()) {
    std::string all;
    for (const auto& p : problems) all += "\n  " + p;
    throw std::logic_error("the scenario's parameter tables:" + all);
  }
  Walk walk;
  walk.visit(&root, "");
  out << preamble;
  for (const Descriptor* d : walk.order) {
    if (d->field_count() == 0) continue;
    out << "\n## " << code(d->name()) << "\n\n";
    std::string at;
    for (const std::string& p : walk.paths[d]) {
      at += (at.empty() ? "" : ", ") + (p.empty() ? std::string("the file's top level") : code(p));
    }
    out << "At " << at << ".\n\n";
    out << "| field | type | default | bounds | unit | meaning | paper | read by |\n";
    out << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    const auto row = [&](const std::string& field, const std::string& type, const ParamSpec* spec,
                         const std::string& note, const std::string& resolver) {
      std::string cells[8] = {field, type, "", "", "", note, "", resolver};
      if (spec != nullptr) {
        cells[2] = default_text(*spec);
        std::string bounds = bounds_text(*spec, nullptr);
        if (*spec->rule != '\0') bounds += (bounds.empty() ? "" : "; ") + std::string(spec->rule);
        cells[3] = bounds;
        cells[4] = spec->unit;
        cells[5] = spec->doc;
        cells[6] = spec->symbol;
        if (*spec->equation != '\0') {
          cells[6] += (cells[6].empty() ? "" : ", ") + std::string(spec->equation);
        }
      }
      out << "|";
      for (const std::string& c : cells) out << " " << (c.empty() ? "" : escape_cell(c)) << " |";
      out << "\n";
    };
    for (int i = 0; i < d->field_count(); ++i) {
      const FieldDescriptor* f = d->field(i);
      const std::string type = proto_type_text(*f);
      bool done = false;
      for (const ParamTable& t : tables) {
        if (d->full_name() != t.message) continue;
        if (t.map_field != nullptr && f->name() == t.map_field) {
          row(code(f->name()), type, nullptr, "one entry per key, the keys below", t.resolver);
          for (const ParamSpec& s : t) {
            row(code(f->name() + "[\"" + s.field + "\"]"), type_name(s.type), &s, "", t.resolver);
          }
          done = true;
        } else if (const ParamSpec* s = t.map_field == nullptr ? t.find(f->name()) : nullptr) {
          row(code(f->name()), type, s, "", t.resolver);
          done = true;
        }
      }
      if (done) continue;
      for (const StructuralField& s : structure) {
        if (d->full_name() == s.message && f->name() == s.field) {
          row(code(f->name()), type, nullptr, s.note, "");
        }
      }
    }
  }
}

}  // namespace armloop::contract
