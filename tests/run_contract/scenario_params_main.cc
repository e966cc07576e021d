// armloop-scenario-params: docs/scenario-parameters.md from the scenario's parameter tables
// (supervisor/scenario_params.h).
//   armloop-scenario-params                 the page, on stdout
//   armloop-scenario-params --write FILE    writes it to FILE
//   armloop-scenario-params --check FILE    exit 1 unless FILE is the page (the lint test)
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "supervisor/scenario_params.h"

int main(int argc, char** argv) {
  const std::string usage = "usage: armloop-scenario-params [--write FILE | --check FILE]\n";
  std::ostringstream page;
  try {
    armloop::supervisor::write_scenario_parameters(page);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  if (argc == 1) {
    std::cout << page.str();
    return 0;
  }
  if (argc != 3) {
    std::cerr << usage;
    return 2;
  }
  const std::string mode = argv[1];
  const std::string file = argv[2];
  if (mode == "--write") {
    std::ofstream out(file);
    out << page.str();
    if (!out) {
      std::cerr << file << ": cannot write\n";
      return 1;
    }
    return 0;
  }
  if (mode != "--check") {
    std::cerr << usage;
    return 2;
  }
  std::ifstream in(file);
  std::stringstream committed;
  committed << in.rdbuf();
  if (in && committed.str() == page.str()) return 0;
  std::istringstream want(page.str()), have(committed.str());
  std::string w, h;
  int line = 0;
  while (true) {
    ++line;
    const bool more_w = static_cast<bool>(std::getline(want, w));
    const bool more_h = static_cast<bool>(std::getline(have, h));
    if (!more_w && !more_h) break;
    if (more_w != more_h || w != h) {
      std::cerr << file << ":" << line << ": differs from the parameter tables\n"
                << "  tables: " << (more_w ? w : "(end of page)") << "\n"
                << "  file:   " << (more_h ? h : "(end of file)") << "\n";
      break;
    }
  }
  std::cerr << "regenerate it: armloop-scenario-params --write " << file << "\n";
  return 1;
}
