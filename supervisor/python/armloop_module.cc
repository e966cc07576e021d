// armloop._armloop: the C++ side of the Python API (supervisor/python/armloop, docs/python.md).
// Thin: every function calls the code the CLI runs (scenario resolution, the in-process run, the
// record reader, the worker pool) and hands its results over as Python values and numpy arrays;
// the per-step loop never sees Python. The GIL is released while a run computes; progress
// callbacks take it back (and may raise, e.g. KeyboardInterrupt, which abandons the run).
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/errors.h"
#include "controller_service/controller_setup.h"
#include "run_contract/scenario_file.h"
#include "supervisor/inprocess_run.h"
#include "supervisor/record_stream.h"
#include "supervisor/run_config.h"
#include "supervisor/run_writer.h"
#include "supervisor/verdict.h"
#include "supervisor/worker_pool.h"

namespace py = pybind11;
using namespace armloop;

namespace {

// The record's rows as one steps × record_row_width array, in record.csv's column order.
py::array_t<double> rows_array(const std::vector<supervisor::StepRow>& steps,
                               const std::vector<supervisor::JointRow>& joints, int joint_count) {
  const std::size_t width = supervisor::record_row_width(joint_count);
  py::array_t<double> a({steps.size(), width});
  double* out = a.mutable_data();
  const auto n = static_cast<std::size_t>(joint_count);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    supervisor::record_row_values(steps[k], &joints[k * n], joint_count, out + k * width);
  }
  return a;
}

// sensitivity.csv's t and per-joint column, or None when the probe did not run.
py::object sensitivity_array(const supervisor::RunRecord& rec) {
  bool any = false;
  for (const auto& r : rec.joints) any = any || std::isfinite(r.sens_true);
  if (!any) return py::none();
  const auto n = static_cast<std::size_t>(rec.joint_count);
  py::array_t<double> a({rec.steps.size(), n + 1});
  double* out = a.mutable_data();
  for (std::size_t k = 0; k < rec.steps.size(); ++k) {
    out[k * (n + 1)] = rec.steps[k].t;
    for (std::size_t i = 0; i < n; ++i) out[k * (n + 1) + 1 + i] = rec.joints[k * n + i].sens_true;
  }
  return std::move(a);
}

py::list events_list(const std::vector<supervisor::EventRow>& events) {
  py::list l;
  for (const auto& e : events) {
    l.append(py::make_tuple(e.step, e.t, e.kind, e.value, e.joint));
  }
  return l;
}

supervisor::RunConfig resolve(const std::string& text, const std::string& path,
                              std::optional<std::uint64_t> seed) {
  return supervisor::parse_scenario(text, path, seed);
}

// The scenario's controllers, as `armloop run` builds them before it runs anything: a weights
// file that cannot be read refuses the scenario (ConfigError, naming the file).
controller::ControllerSet build(const supervisor::RunConfig& cfg, const std::string& path) {
  try {
    return controller::build_controllers(cfg, cfg.controllers);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw ConfigError(path + ": " + e.what());
  }
}

py::dict scenario_info(const supervisor::RunConfig& cfg) {
  py::dict d;
  d["name"] = cfg.name;
  d["description"] = cfg.description;
  d["joint_count"] = cfg.joint_count();
  d["dt"] = cfg.dt();
  d["steps"] = cfg.steps;
  d["seed"] = cfg.seed;
  std::vector<std::string> labels;
  for (const auto& c : cfg.controllers) labels.push_back(c.label());
  d["controllers"] = labels;
  return d;
}

// Calls the Python progress callback with the GIL held; a Python exception it raises (or a
// pending signal: Ctrl-C) propagates as error_already_set through the run, which abandons it.
// `callback` is held by reference: the function is copied while the GIL is released, and a copy
// of a py::object would touch its reference count without it.
std::function<void(std::uint64_t)> progress_of(const py::object& callback, std::uint64_t steps) {
  const py::object* held = &callback;
  return [held, steps](std::uint64_t k) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!held->is_none()) (*held)(k, steps);
  };
}

}  // namespace

PYBIND11_MODULE(_armloop, m) {
  m.doc() = "The C++ core of armloop's Python API; use the armloop package, not this module.";

  // C++ errors as the package's exception classes (armloop/errors.py). The classes are held for
  // the interpreter's life (leaked: never released after it has finalized).
  py::module_ errors = py::module_::import("armloop.errors");
  static const auto* scenario_error = new py::object(errors.attr("ScenarioError"));
  static const auto* record_error = new py::object(errors.attr("RunDirError"));
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      PyErr_SetString(scenario_error->ptr(), e.what());
    } catch (const InputError& e) {
      PyErr_SetString(record_error->ptr(), e.what());
    }
  });

  m.def(
      "check_scenario",
      [](const std::string& text, const std::string& path, std::optional<std::uint64_t> seed) {
        const supervisor::RunConfig cfg = resolve(text, path, seed);
        build(cfg, path);
        return scenario_info(cfg);
      },
      py::arg("text"), py::arg("path"), py::arg("seed") = py::none(),
      "Resolves and validates a scenario's text as `armloop run` does (the gain check included, "
      "the controllers built: their weights files read); returns its name, joint count, dt, "
      "steps, seed and controller labels.");

  m.def(
      "read_scenario_text",
      [](const std::string& path) { return py::bytes(contract::read_scenario_text(path)); },
      py::arg("path"),
      "A scenario file's bytes (regular files up to 1 MiB; anything else raises naming it).");

  m.def(
      "scenario_to_json",
      [](const std::string& text, const std::string& path) {
        const auto source = contract::ScenarioSource::parse(text, path);
        std::string json;
        google::protobuf::util::JsonPrintOptions o;
        o.preserve_proto_field_names = true;
        if (!google::protobuf::util::MessageToJsonString(source.proto(), &json, o).ok()) {
          throw ConfigError(path + ": the scenario does not print as JSON");
        }
        return json;
      },
      py::arg("text"), py::arg("path"),
      "The scenario as JSON (idl/scenario.proto's field names); syntax errors name file:line.");

  m.def(
      "scenario_from_json",
      [](const std::string& json, const std::string& path) {
        scenario::Scenario s;
        const auto status = google::protobuf::util::JsonStringToMessage(json, &s);
        if (!status.ok()) {
          throw ConfigError(path + ": " + std::string(status.message()));
        }
        std::string text;
        google::protobuf::TextFormat::Printer printer;
        printer.SetUseUtf8StringEscaping(true);  // "ω" stays ω
        printer.PrintToString(s, &text);
        return text;
      },
      py::arg("json"), py::arg("path"),
      "A scenario's text format from its JSON form; an unknown field or a value of the wrong type "
      "raises naming it.");

  m.def(
      "run_inprocess",
      [](const std::string& text, const std::string& path, std::optional<std::uint64_t> seed,
         const std::string& out_dir, bool figures, bool probe, bool print_summary,
         const py::object& progress) {
        const supervisor::RunConfig cfg = resolve(text, path, seed);
        controller::ControllerSet controllers = build(cfg, path);
        if (!out_dir.empty()) supervisor::check_run_dir(out_dir);
        supervisor::InProcessRunOptions o;
        o.scenario_path = path;
        o.out_dir = out_dir;
        o.figures = figures;
        o.probe = probe;
        o.print_summary = print_summary;
        o.progress = progress_of(progress, cfg.steps);
        supervisor::InProcessRun run;
        {
          py::gil_scoped_release nogil;
          run = supervisor::run_scenario_inprocess(cfg, controllers, o);
        }
        py::dict d;
        d["rows"] = rows_array(run.record.steps, run.record.joints, run.record.joint_count);
        d["sensitivity"] = sensitivity_array(run.record);
        d["events"] = events_list(run.record.events);
        d["joint_count"] = run.record.joint_count;
        d["steps_expected"] = run.record.steps_expected;
        d["summary_json"] = run.summary_json;
        d["verdict"] = supervisor::verdict_name(run.verdict.status);
        return d;
      },
      py::arg("text"), py::arg("path"), py::arg("seed"), py::arg("out_dir"), py::arg("figures"),
      py::arg("probe"), py::arg("print_summary"), py::arg("progress"),
      "Runs a scenario in-process as `armloop run --mode inprocess` does; writes out_dir unless "
      "it is empty.");

  m.def(
      "read_record",
      [](const std::string& path) {
        const supervisor::RecordFile f = supervisor::read_record_file(path);
        py::dict d;
        d["rows"] = rows_array(f.record.steps, f.record.joints, f.info.joint_count);
        d["events"] = events_list(f.record.events);
        d["joint_count"] = f.info.joint_count;
        d["scenario"] = f.info.scenario;
        d["mode"] = f.info.mode;
        d["dt"] = f.info.dt;
        d["steps_expected"] = f.info.steps_expected;
        d["controllers"] = f.info.controller;
        d["ended"] = f.ended;
        d["samples_lost"] = f.record.samples_lost;
        d["bytes_truncated"] = f.bytes_truncated;
        d["run_id"] = f.info.run_id;
        return d;
      },
      py::arg("path"),
      "record.pb read back (up to its last whole entry): rows, events and the header's fields.");

  m.def("record_columns_json", &supervisor::record_columns_json, py::arg("joint_count"),
        py::arg("with_sensitivity") = false, "columns.json's text for n joints.");

  m.def(
      "verdict_exit_code",
      [](const std::string& status) {
        for (auto s :
             {supervisor::VerdictStatus::kOk, supervisor::VerdictStatus::kDegraded,
              supervisor::VerdictStatus::kFailedExpectations, supervisor::VerdictStatus::kDiverged,
              supervisor::VerdictStatus::kFailed, supervisor::VerdictStatus::kInterrupted}) {
          if (status == supervisor::verdict_name(s)) return supervisor::verdict_exit_code(s);
        }
        throw py::value_error("unknown verdict status '" + status + "'");
      },
      py::arg("status"), "The exit code `armloop run` gives a run of this verdict.");

  m.def(
      "run_many",
      [](const std::vector<std::pair<std::string, std::string>>& scenarios, int workers,
         const py::object& progress) {
        std::vector<supervisor::RunConfig> configs;
        configs.reserve(scenarios.size());
        for (const auto& [text, path] : scenarios) configs.push_back(resolve(text, path, {}));
        std::vector<std::string> summaries(configs.size());
        {
          py::gil_scoped_release nogil;
          supervisor::run_on_workers(
              configs.size(), workers,
              [&](std::size_t i) {
                controller::ControllerSet controllers = build(configs[i], scenarios[i].second);
                supervisor::InProcessRunOptions o;
                o.probe = false;
                summaries[i] =
                    supervisor::run_scenario_inprocess(configs[i], controllers, o).summary_json;
              },
              [&](std::size_t done, std::size_t total) {
                py::gil_scoped_acquire gil;
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                if (!progress.is_none()) progress(done, total);
              },
              [&](std::size_t i) { return "run " + std::to_string(i); });
        }
        return summaries;
      },
      py::arg("scenarios"), py::arg("workers"), py::arg("progress"),
      "Runs (text, path) scenarios in-process on `workers` threads (0: every core); returns each "
      "run's summary.json text, in order.");
}
